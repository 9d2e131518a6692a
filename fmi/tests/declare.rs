//! `srths_fmi::variables!` gives the table a hand-numbered one would be, and `from_values`
//! reads every annotated field, nested ones and each supported field type included; the
//! typed handles read and write their variables' slots.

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
}

srths_fmi::variables! {
    params Params;
    /// A nested field.
    inner: Inner {
        pub GAIN => gain = parameter("inner.gain", 2.5, None, Range::Any, "Gain");
    }
    pub COUNT => count = integer_parameter("count", 3, Range::Between(1.0, 10.0), "Count");
    pub SEED => seed = integer_parameter("seed", 7, Range::NonNegative, "Seed");
    pub STEPS => steps = integer_parameter("steps", -4, Range::Any, "Steps");
    pub ON => on = boolean_parameter("on", true, "Switch");
    pub FILE => file = string_parameter("file", "a.txt", "File name");
    pub U = [input("u[1]", 0.0, Some("m"), "Input 1, m"), input("u[2]", 0.0, Some("m"), "Input 2, m")];
    pub Y = output("y", Some("m"), [U[0], U[1]], "Output, m");
    pub W = calculated_parameter("w", Some("rad/s"), "Frequency, rad/s");
    pub NOTE => _ = string_parameter("note", "", "Read by the model, not a field");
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
        Variable::string_parameter(10, "note", "", "Read by the model, not a field"),
    ];
    assert_eq!(VARIABLES, &hand[..]);
    assert_eq!(
        (*GAIN, *U[1], *Y, *W, *NOTE),
        (hand[0], hand[7], hand[8], hand[9], hand[10])
    );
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
        }
    );
}

#[test]
fn handles_read_and_write_their_own_slots() {
    let mut values = Values::start(VARIABLES);
    values.set_real(Y, 1.5);
    values.set_real(U[1], -2.0);
    values.set_integer(STEPS, 9);
    values.set_boolean(ON, false);
    values.set_string(FILE, "b.txt");
    assert_eq!(
        (values.real(Y), values.real(U[0]), values.real(U[1])),
        (1.5, 0.0, -2.0)
    );
    assert_eq!((values.integer(STEPS), values.integer(COUNT)), (9, 3));
    assert!(!values.boolean(ON));
    assert_eq!((values.string(FILE), values.string(NOTE)), ("b.txt", ""));
    assert_eq!(format!("{GAIN:?}"), "Real(\"inner.gain\", vr 0)");
}

#[test]
#[should_panic(expected = "variable 'seed' is not a Real")]
fn a_handle_of_another_type_is_refused() {
    let _ = srths_fmi::Real::new(*SEED);
}
