// An output depending on a variable that is not declared: the name does not resolve.
srths_fmi::variables! {
    pub U = input("u", 0.0, Some("m"), "Input, m");
    pub Y = output("y", Some("m"), [V], "Output, m");
}

fn main() {}
