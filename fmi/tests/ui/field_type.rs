// A field of another type than its variable's (an f64 filled from an Integer): does not compile.
pub struct Order {
    n: f64,
}

srths_fmi::variables! {
    params Order;
    pub N => n = integer_parameter("n", 3, srths_fmi::Range::Any, "Order");
}

fn main() {}
