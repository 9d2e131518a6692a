//! `srths_fmi::variables!` gives the table a hand-numbered one would be, and `from_values`
//! reads every annotated field, nested ones and each supported field type included.

use srths_fmi::{Range, Values, Variable};

#[derive(Clone, Debug, PartialEq)]
struct Inner {
    gain: f64,
}

#[derive(Clone, Debug, PartialEq)]
struct Params {
    inner: Inner,
    count: usize,
    seed: u64,
    steps: i32,
    on: bool,
    file: String,
    untouched: f64,
}

const BASE: Params = Params {
    inner: Inner { gain: 0.0 },
    count: 0,
    seed: 0,
    steps: 0,
    on: false,
    file: String::new(),
    untouched: 42.0,
};

srths_fmi::variables! {
    params Params = BASE;
    /// A nested field.
    pub GAIN => inner.gain = parameter("inner.gain", 2.5, None, Range::Any, "Gain");
    pub COUNT => count = integer_parameter("count", 3, Range::Between(1.0, 10.0), "Count");
    pub SEED => seed = integer_parameter("seed", 7, Range::NonNegative, "Seed");
    pub STEPS => steps = integer_parameter("steps", -4, Range::Any, "Steps");
    pub ON => on = boolean_parameter("on", true, "Switch");
    pub FILE => file = string_parameter("file", "a.txt", "File name");
    pub U = [input("u[1]", 0.0, Some("m"), "Input 1, m"), input("u[2]", 0.0, Some("m"), "Input 2, m")];
    pub Y = output("y", Some("m"), [U[0], U[1]], "Output, m");
    pub W = calculated_parameter("w", Some("rad/s"), "Frequency, rad/s");
}

#[test]
fn the_generated_table_is_the_hand_numbered_one() {
    let hand = [
        Variable::parameter(0, "inner.gain", 2.5, None, Range::Any, "Gain"),
        Variable::integer_parameter(1, "count", 3, Range::Between(1.0, 10.0), "Count"),
        Variable::integer_parameter(2, "seed", 7, Range::NonNegative, "Seed"),
        Variable::integer_parameter(3, "steps", -4, Range::Any, "Steps"),
        Variable::boolean_parameter(4, "on", true, "Switch"),
        Variable::string_parameter(5, "file", "a.txt", "File name"),
        Variable::input(6, "u[1]", 0.0, Some("m"), "Input 1, m"),
        Variable::input(7, "u[2]", 0.0, Some("m"), "Input 2, m"),
        Variable::output(8, "y", Some("m"), &[6, 7], "Output, m"),
        Variable::calculated_parameter(9, "w", Some("rad/s"), "Frequency, rad/s"),
    ];
    assert_eq!(VARIABLES, &hand[..]);
    assert_eq!((GAIN, U[1], Y, W), (hand[0], hand[7], hand[8], hand[9]));
    srths_fmi::variable::check_table(VARIABLES).unwrap();
}

#[test]
fn from_values_reads_every_annotated_field() {
    let values = Values::start(VARIABLES);
    let p = Params::from_values(&values);
    assert_eq!(
        p,
        Params {
            inner: Inner { gain: 2.5 },
            count: 3,
            seed: 7,
            steps: -4,
            on: true,
            file: "a.txt".into(),
            untouched: 42.0,
        }
    );
}
