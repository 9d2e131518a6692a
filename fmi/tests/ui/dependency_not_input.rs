// An output depending on a parameter, not an input: the const assertion fails the build.
srths_fmi::variables! {
    pub T = parameter("T", 1.0, Some("s"), srths_fmi::Range::Positive, "Time constant, s");
    pub Y = output("y", Some("m"), [T], "Output, m");
}

fn main() {}
