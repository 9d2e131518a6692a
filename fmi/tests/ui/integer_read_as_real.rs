// An Integer variable read as a Real: its handle is an `Integer`, and `Values::real` takes a
// `Real`, so this does not compile (before the typed handles it compiled and read the unused
// Real slot of the variable).
srths_fmi::variables! {
    pub N = integer_parameter("n", 3, srths_fmi::Range::Any, "Order");
    pub Y = output("y", None, [], "Output");
}

fn main() {
    let mut values = srths_fmi::Values::start(VARIABLES);
    let n: f64 = values.real(N);
    values.set_integer(Y, 1);
    let _ = n;
}
