// A parameter without `=> field` in a table with a params struct: setting it would have no
// effect, so it does not compile (before, `from_values` kept the base value silently).
pub struct Lag {
    t: f64,
}

srths_fmi::variables! {
    params Lag;
    pub T => t = parameter("T", 1.0, Some("s"), srths_fmi::Range::Positive, "Time constant, s");
    pub K = parameter("K", 2.0, None, srths_fmi::Range::Any, "Gain");
}

fn main() {}
