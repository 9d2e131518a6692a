// A field of the params struct (here of a nested one) that no variable fills: does not compile
// (before, `from_values` started from a base value and kept it).
pub struct Gains {
    k: f64,
    n: i32,
}

pub struct Lag {
    t: f64,
    gains: Gains,
}

srths_fmi::variables! {
    params Lag;
    pub T => t = parameter("T", 1.0, Some("s"), srths_fmi::Range::Positive, "Time constant, s");
    gains: Gains {
        pub K => k = parameter("gains.k", 2.0, None, srths_fmi::Range::Any, "Gain");
    }
}

fn main() {}
