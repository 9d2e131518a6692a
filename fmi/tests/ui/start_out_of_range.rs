// A start value outside the parameter's range: the const assertion fails the build.
srths_fmi::variables! {
    pub T = parameter("T", 0.0, Some("s"), srths_fmi::Range::Positive, "Time constant, s");
}

fn main() {}
