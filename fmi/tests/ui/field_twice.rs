// A field of the params struct filled by two variables: does not compile.
pub struct Lag {
    k: f64,
}

srths_fmi::variables! {
    params Lag;
    pub K => k = parameter("k", 2.0, None, srths_fmi::Range::Any, "Gain");
    pub K2 => k = parameter("k2", 2.0, None, srths_fmi::Range::Any, "Gain");
}

fn main() {}
