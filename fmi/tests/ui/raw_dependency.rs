// An output giving its dependencies as bare value references, not names: refused.
srths_fmi::variables! {
    pub U = input("u", 0.0, Some("m"), "Input, m");
    pub Y = output("y", Some("m"), &[0], "Output, m");
}

fn main() {}
