// Two variables named "u": the const assertion over the table fails the build.
srths_fmi::variables! {
    pub U = input("u", 0.0, Some("m"), "Input, m");
    pub U2 = input("u", 0.0, Some("m"), "Second input, m");
    pub Y = output("y", Some("m"), [U], "Output, m");
}

fn main() {}
