// A handle written by hand on a variable of another type: the kind check of Handle::new fails
// the build when the handle is a const.
use srths_fmi::{Range, Real, Variable};

pub const N: Real = Real::new(Variable::integer_parameter(0, "n", 3, Range::Any, "Order"));

fn main() {
    let _ = N;
}
