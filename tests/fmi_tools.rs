//! What an importer integrating FMUs from several vendors meets (issue 14), through HeliElastic's
//! C ABI: the measured feedthrough against `<ModelStructure>`, the stick saturation and the
//! input bounds, the bounded work of fmi2DoStep and fmi2LastSuccessfulTime, the ground, the
//! declared ranges against initialization, sealed FMU states (bit flips, truncations, forged
//! headers) and a seeded random call sequence. Run with `cargo test --release --test fmi_tools`.

mod common;

use common::*;
use helielastic::fmi::types::*;
use helielastic::fmu::exports::*;
use helielastic::fmu::model_description_xml;
use helielastic::vocabulary::variables::{self, Causality, Type, VARIABLES};

const H: f64 = 0.01;

/// A small deterministic generator (xorshift64*), so that every run makes the same calls.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())]
    }
}

fn last_successful_time(f: &Fmu) -> (fmi2Status, f64) {
    let mut t = f64::NAN;
    let st = unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut t) };
    (st, t)
}

fn row(name: &str) -> &'static variables::Var {
    variables::by_name(name).unwrap()
}

fn input_names() -> Vec<&'static str> {
    VARIABLES.iter().filter(|v| v.causality == Causality::Input).map(|v| v.name).collect()
}

fn output_names() -> Vec<&'static str> {
    VARIABLES.iter().filter(|v| v.causality == Causality::Output).map(|v| v.name).collect()
}

// ------------------------------------------------------------------ 2. ModelStructure

/// The direct feedthrough measured at one communication point: the change of each output when
/// one input changes and no time passes (fmi2SetReal, then fmi2GetReal: the outputs of the same
/// state with the new input). A state of the model cannot change (bitwise) without a step.
fn measured_feedthrough() -> Vec<(&'static str, Vec<&'static str>)> {
    let f = Fmu::new("feedthrough");
    f.init();
    f.run(0.0, H, 5); // off the trim point, so that every rate and flap is non-zero
    let y0 = f.outputs();
    let mut deps: Vec<(&str, Vec<&str>)> = output_names().into_iter().map(|o| (o, vec![])).collect();
    for input in input_names() {
        // 1 % of stick travel or 1 m/s of wind: inside every range, far above roundoff
        assert!(f.set_real(vr(input), 1.0) <= fmi2Warning, "{}", f.log_text());
        let y1 = f.outputs();
        assert_eq!(f.set_real(vr(input), 0.0), fmi2OK);
        assert_eq!(f.outputs(), y0, "setting {input} back restores the outputs");
        for (k, (_, d)) in deps.iter_mut().enumerate() {
            if y1[k].to_bits() != y0[k].to_bits() {
                d.push(input);
            }
        }
    }
    deps
}

#[test]
fn model_structure_lists_the_measured_direct_feedthrough() {
    let measured = measured_feedthrough();
    let mut mismatches = vec![];
    for (output, inputs) in &measured {
        let declared: Vec<&str> = row(output).depends_on.expect("every output declares its dependencies").to_vec();
        if declared != *inputs {
            mismatches.push(format!("{output}: declared {declared:?}, measured {inputs:?}"));
        }
    }
    assert!(mismatches.is_empty(), "the variable table's dependencies disagree:\n{}", mismatches.join("\n"));
    // the states have none; the loads and the stick positions have theirs
    for s in ["u", "p", "q", "r", "phi", "psi", "altitude", "beta0", "lambda0"] {
        assert!(row(s).depends_on.unwrap().is_empty(), "{s}");
    }
    assert_eq!(row("collective_pct").depends_on.unwrap(), ["collective_delta"]);
    // and the XML says the same: `dependencies` of each output are the 1-based indices of its inputs
    let xml = model_description_xml();
    let outputs_part = &xml[xml.find("<Outputs>").unwrap()..xml.find("</Outputs>").unwrap()];
    for (output, inputs) in &measured {
        let index = VARIABLES.iter().position(|v| v.name == *output).unwrap() + 1;
        let want: Vec<String> =
            inputs.iter().map(|i| (VARIABLES.iter().position(|v| v.name == *i).unwrap() + 1).to_string()).collect();
        let element = format!("<Unknown index=\"{index}\" dependencies=\"{}\"/>", want.join(" "));
        assert!(outputs_part.contains(&element), "{output}: {element} not in <Outputs>");
    }
}

/// Over a vanishing step h the outputs without feedthrough respond to an input change by O(h)
/// (they are states, or functions of the states only): the response at h = 1e-3 s is about 10
/// times that at 1e-4 s and vanishes with h; those with feedthrough keep their jump.
#[test]
fn outputs_without_feedthrough_respond_to_inputs_only_through_a_step() {
    // integrator 1 (one Dormand-Prince over all states) carries no predictor history that an
    // input change would reset: the two runs differ by the input only
    let f = Fmu::new("vanishing");
    assert_eq!(f.set_integer(vr("integrator"), 1), fmi2OK);
    f.init();
    f.run(0.0, H, 5);
    let t0 = 5.0 * H;
    let start = f.get_state();
    let response = |input: &str, h: f64| -> Vec<f64> {
        assert_eq!(f.set_state(start), fmi2OK);
        assert_eq!(f.step(t0, h), fmi2OK, "{}", f.log_text());
        let base = f.outputs();
        assert_eq!(f.set_state(start), fmi2OK);
        assert!(f.set_real(vr(input), 1.0) <= fmi2Warning);
        assert_eq!(f.step(t0, h), fmi2OK, "{}", f.log_text());
        let y = f.outputs();
        y.iter().zip(&base).map(|(a, b)| (a - b).abs()).collect()
    };
    let names = output_names();
    for input in ["collective_delta", "longitudinal_delta", "wind_down"] {
        let (big, small) = (response(input, 1e-3), response(input, 1e-4));
        for (k, o) in names.iter().enumerate() {
            let direct = row(o).depends_on.unwrap().contains(&input);
            if direct {
                // the jump stays as h -> 0 (within a factor 2 between the two steps)
                assert!(small[k] > 0.5 * big[k] && small[k] > 0.0, "{o} <- {input}: {} vs {}", big[k], small[k]);
            } else if big[k] > 0.0 {
                // O(h) or smaller (the velocities respond to an acceleration: O(h); the
                // positions to a velocity change: O(h²))
                assert!(small[k] < 0.2 * big[k], "{o} <- {input}: {:e} at 1e-3 s, {:e} at 1e-4 s", big[k], small[k]);
            }
        }
    }
    f.free_state(start);
}

// ------------------------------------------------------------------ 1., 9. the description

#[test]
fn display_units_and_metadata_are_declared() {
    let xml = model_description_xml();
    for (unit, display) in [("rad", "deg"), ("rad/s", "deg/s"), ("m/s", "kn"), ("m", "ft"), ("m/s", "ft/min")] {
        let start = xml.find(&format!("<Unit name=\"{unit}\">")).unwrap_or_else(|| panic!("{unit}"));
        let end = start + xml[start..].find("</Unit>").unwrap();
        assert!(xml[start..end].contains(&format!("<DisplayUnit name=\"{display}\"")), "{unit}: {display}");
    }
    for (name, display) in
        [("phi", "deg"), ("p", "deg/s"), ("airspeed", "kn"), ("altitude", "ft"), ("vertical_speed", "ft/min")]
    {
        assert_eq!(row(name).display_unit, Some(display), "{name}");
    }
    // 100 kt is 51.444 m/s: the factor of kn is 3600/1852 exactly
    assert!(xml.contains(&format!("<DisplayUnit name=\"kn\" factor=\"{:?}\"/>", 3600.0 / 1852.0)));
    for attr in ["author=\"", "version=\"", "copyright=\"Copyright (c) ", "license=\"MIT\"", "generationTool=\""] {
        assert!(xml.contains(attr), "{attr}");
    }
    // the date is that of the source (SOURCE_DATE_EPOCH or the commit), an xs:dateTime in UTC
    let at = xml.find("generationDateAndTime=\"").expect("generationDateAndTime") + 23;
    let date = &xml[at..at + 20];
    assert!(date.ends_with('Z') && date.as_bytes()[10] == b'T', "{date}");
}

// ------------------------------------------------------------------ 3. inputs

#[test]
fn sticks_saturate_at_the_stops_with_one_warning_and_winds_are_bounded() {
    let f = Fmu::new("sticks");
    f.init();
    let trim = f.get_real("collective_pct");
    assert!(trim > 0.0 && trim < 100.0);
    f.clear_log();
    // 80 % more collective than the trim: beyond the stop, held at 100 %, one warning
    assert_eq!(f.set_real(vr("collective_delta"), 80.0), fmi2Warning);
    f.assert_logged_parts(
        helielastic::fmi::types::fmi2Warning,
        "logStatusWarning",
        &["collective stick saturated", "held at 100 %"],
    );
    assert_eq!(f.get_real("collective_pct"), 100.0);
    assert_eq!(f.get_real("collective_delta"), 80.0, "the input keeps its value");
    // the second saturation is not reported again
    assert_eq!(f.set_real(vr("pedal_delta"), -100.0), fmi2OK);
    assert_eq!(f.get_real("pedal_pct"), 0.0);
    let warnings = f.messages().iter().filter(|e| e.category == "logStatusWarning").count();
    assert_eq!(warnings, 1, "{}", f.log_text());
    assert_eq!(f.step(0.0, H), fmi2OK);
    assert_eq!(f.get_real("collective_pct"), 100.0);
    // the declared bounds: inside accepted, outside refused naming the input and its range
    for name in ["collective_delta", "lateral_delta", "longitudinal_delta", "pedal_delta", "wind_north", "wind_down"] {
        let v = row(name);
        let (lo, hi) = (v.min.unwrap(), v.max.unwrap());
        assert!(f.set_real(v.vr, hi) <= fmi2Warning && f.set_real(v.vr, lo) <= fmi2Warning, "{name}");
        for bad in [hi + 1e-9 * hi.abs().max(1.0), lo - 1.0, 1e300, f64::NAN, f64::INFINITY] {
            assert_eq!(f.set_real(v.vr, bad), fmi2Error, "{name} = {bad}");
        }
        f.assert_logged_parts(
            helielastic::fmi::types::fmi2Error,
            "logStatusError",
            // the last bad value is infinite: refused as non-finite, naming the variable
            &["fmi2SetReal: variable", &format!("`{name}` = inf is not a finite number")],
        );
        assert_eq!(f.get_real(name), lo, "a refused value changes nothing");
        assert!(f.set_real(v.vr, 0.0) <= fmi2Warning);
    }
    assert_eq!(f.set_real(vr("wind_east"), 1e4), fmi2Error);
    f.assert_logged_parts(
        helielastic::fmi::types::fmi2Error,
        "logStatusError",
        &["input `wind_east` = 10000 is out of range: allowed [-50, 50]"],
    );
    // every input states its sign convention
    for v in VARIABLES.iter().filter(|v| v.causality == Causality::Input) {
        assert!(v.description.contains("positive"), "{}: {}", v.name, v.description);
    }
    // fmi2Reset reports a saturation again
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    f.init();
    assert_eq!(f.set_real(vr("collective_delta"), 100.0), fmi2Warning);
}

// ------------------------------------------------------------------ 4. bounded work

#[test]
fn steps_do_bounded_work_and_last_successful_time_tells_the_truth() {
    let f = Fmu::new("budget");
    f.init();
    f.run(0.0, H, 2);
    let t = 2.0 * H;
    let before = f.outputs();
    let s = f.get_state();
    // far beyond the budget: refused at once, nothing done
    for h in [1e6, 1e300] {
        assert_eq!(f.set_state(s), fmi2OK);
        assert_eq!(f.step(t, h), fmi2Discard, "h = {h}");
        f.assert_logged_parts(
            helielastic::fmi::types::fmi2Discard,
            "logStatusDiscard",
            &["fmi2DoStep", "internal steps", "at most"],
        );
        assert_eq!(last_successful_time(&f), (fmi2OK, t));
        assert_eq!(f.outputs(), before);
        assert_eq!(f.step(t, H), fmi2Error, "step failed: no further step");
    }
    // the instance goes on from a state
    assert_eq!(f.set_state(s), fmi2OK);
    assert_eq!(f.step(t, H), fmi2OK);
    assert_eq!(last_successful_time(&f), (fmi2OK, t + H));
    f.free_state(s);
    // within the a-priori bound but beyond the budget of evaluations, which shrinks with the
    // blade elements (4000 here: 5000 evaluations, a few simulated seconds): stopped by the
    // budget, the state as before the step
    let b = Fmu::new("budget2");
    assert_eq!(b.set_integer(vr("Nr"), 200), fmi2OK);
    b.init();
    let before = b.outputs();
    assert_eq!(b.step(0.0, 100.0), fmi2Discard);
    b.assert_logged_parts(
        helielastic::fmi::types::fmi2Discard,
        "logStatusDiscard",
        &["work budget of 5000", "evaluations"],
    );
    assert_eq!(last_successful_time(&b), (fmi2OK, 0.0));
    assert_eq!(b.outputs(), before);
    // where t + h = t in floating point, the step is refused (time would stand still)
    let g = Fmu::new("still");
    assert_eq!(g.set_boolean(vr("trim_on_init"), false), fmi2OK);
    assert_eq!(g.setup(1e17), fmi2OK);
    assert_eq!(g.enter(), fmi2OK);
    assert_eq!(g.exit(), fmi2OK);
    assert_eq!(g.step(1e17, 1.0), fmi2Error);
    g.assert_logged_parts(helielastic::fmi::types::fmi2Error, "logStatusError", &["t + h = t"]);
    assert_eq!(last_successful_time(&g), (fmi2OK, 1e17));
}

// ------------------------------------------------------------------ 5. the ground

#[test]
fn reaching_the_ground_ends_the_run_at_the_contact() {
    let f = Fmu::new("ground");
    let ground = 1590.2; // 10 m below the initial altitude
    assert_eq!(f.set_real(vr("ground_altitude"), ground), fmi2OK);
    f.init();
    assert!(f.set_real(vr("collective_delta"), -30.0) <= fmi2Warning);
    // one long step: the contact inside it ends the run there
    assert_eq!(f.step(0.0, 20.0), fmi2Discard, "{}", f.log_text());
    f.assert_logged_parts(
        helielastic::fmi::types::fmi2Discard,
        "logStatusDiscard",
        &["ground contact at t = ", "vertical speed"],
    );
    let (st, t_contact) = last_successful_time(&f);
    assert_eq!(st, fmi2OK);
    assert!(t_contact > 0.0 && t_contact < 20.0, "{t_contact}");
    let msg = f.messages().into_iter().rev().find(|e| e.category == "logStatusDiscard").unwrap().message;
    assert!(msg.contains(&format!("t = {t_contact} s")), "{msg}");
    let alt = f.get_real("altitude");
    assert!((alt - ground).abs() <= 1e-3, "altitude {alt} at the contact, ground {ground}");
    assert!(f.get_real("vertical_speed") < 0.0);
    assert_eq!(f.step(t_contact, H), fmi2Error, "the run has ended");
    // the same contact with communication steps of 0.01 s
    let g = Fmu::new("ground2");
    assert_eq!(g.set_real(vr("ground_altitude"), ground), fmi2OK);
    g.init();
    assert!(g.set_real(vr("collective_delta"), -30.0) <= fmi2Warning);
    let mut t = 0.0;
    let mut k = 0;
    while g.step(t, H) == fmi2OK {
        k += 1;
        t = k as f64 * H;
        assert!(k < 2000, "no contact within 20 s");
    }
    let (_, t2) = last_successful_time(&g);
    // the same trajectory up to a contact located to 1 mm of height: the times agree to 1 mm
    // over the sink rate (> 1 m/s here)
    assert!((t2 - t_contact).abs() < 2e-3, "{t2} vs {t_contact}");
    // the ground must be below the start
    let h = Fmu::new("ground3");
    assert_eq!(h.set_real(vr("ground_altitude"), 2000.0), fmi2OK);
    assert_eq!(h.setup(0.0), fmi2OK);
    assert_eq!(h.enter(), fmi2OK);
    assert_eq!(h.exit(), fmi2Error);
    h.assert_logged_parts(
        helielastic::fmi::types::fmi2Error,
        "logStatusError",
        &["`ground_altitude` = 2000", "`initial_altitude` = 1600.2"],
    );
}

#[test]
fn euler_angles_stay_in_their_principal_ranges_over_a_departure() {
    // the untrimmed aircraft (centred sticks) departs and tumbles: the angles stay wrapped
    let f = Fmu::new("tumble");
    for (name, x) in [("Nr", 5), ("Nw", 12)] {
        assert_eq!(f.set_integer(vr(name), x), fmi2OK);
    }
    assert_eq!(f.set_boolean(vr("elastic_blade"), false), fmi2OK);
    assert_eq!(f.set_boolean(vr("trim_on_init"), false), fmi2OK);
    assert_eq!(f.set_real(vr("initial_altitude"), 5000.0), fmi2OK);
    f.init();
    let (mut t, pi) = (0.0, std::f64::consts::PI);
    for _ in 0..300 {
        if f.step(t, 0.05) != fmi2OK {
            break;
        }
        t += 0.05;
        let (phi, theta, psi) = (f.get_real("phi"), f.get_real("theta"), f.get_real("psi"));
        assert!(phi > -pi && phi <= pi && psi > -pi && psi <= pi, "t = {t}: phi {phi}, psi {psi}");
        assert!(theta.abs() <= pi / 2.0, "t = {t}: theta {theta}");
    }
}

// ------------------------------------------------------------------ 7. ranges vs initialization

/// Each bound of each parameter's declared range, the others at their start values, passes
/// initialization (the trim included); combinations that break a joint rule are refused naming
/// both parameters.
#[test]
fn declared_ranges_agree_with_initialization() {
    let mut refused = vec![];
    for v in VARIABLES.iter().filter(|v| v.causality == Causality::Parameter) {
        let values: Vec<f64> = match v.ty {
            Type::Real | Type::Integer => [v.min, v.max].into_iter().flatten().collect(),
            Type::Boolean => vec![0.0, 1.0],
            Type::String => continue,
        };
        for x in values {
            if v.name == "ground_altitude" && x >= 1600.2 {
                continue; // above the initial altitude: the joint rule, checked below
            }
            let f = Fmu::new("bounds");
            if v.name == "blade_root" && x == 1.0 {
                // the hinged blade with the default 46.39 rad/s is the joint rule of blade_frequency,
                // rotor_speed and blade_root (tests/blade_dynamics.rs); with its own stiffness it initializes
                assert_eq!(f.set_real(VARIABLES.iter().find(|w| w.name == "blade_frequency").unwrap().vr, 0.0), fmi2OK);
            }
            let st = match v.ty {
                Type::Real => f.set_real(v.vr, x),
                Type::Integer => f.set_integer(v.vr, x as i32),
                _ => f.set_boolean(v.vr, x != 0.0),
            };
            assert_eq!(st, fmi2OK, "{} = {x}", v.name);
            assert_eq!(f.setup(0.0), fmi2OK);
            assert_eq!(f.enter(), fmi2OK);
            if f.exit() != fmi2OK {
                refused.push(format!("{} = {x}: {}", v.name, f.log_text()));
            }
        }
    }
    assert!(refused.is_empty(), "declared bounds refused by initialization:\n{}", refused.join("\n"));
    // a joint rule: the elastic blade's frequency above its floor at the rotor speed
    let f = Fmu::new("joint");
    assert_eq!(f.set_real(vr("blade_frequency"), 30.0), fmi2OK);
    assert_eq!(f.set_real(vr("rotor_speed"), 32.0), fmi2OK);
    assert_eq!(f.setup(0.0), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2Error);
    f.assert_logged_parts(
        helielastic::fmi::types::fmi2Error,
        "logStatusError",
        &["`blade_frequency` = 30", "`rotor_speed` = 32", "at least", "floor"],
    );
    // a combination of bounds the aircraft cannot trim: refused naming the parameters
    let g = Fmu::new("joint2");
    assert_eq!(g.set_real(vr("mass"), 10000.0), fmi2OK);
    assert_eq!(g.set_real(vr("initial_altitude"), 5000.0), fmi2OK);
    assert_eq!(g.setup(0.0), fmi2OK);
    assert_eq!(g.enter(), fmi2OK);
    assert_eq!(g.exit(), fmi2Error);
    g.assert_logged_parts(
        helielastic::fmi::types::fmi2Error,
        "logStatusError",
        &["`mass` = 10000", "`initial_altitude` = 5000", "trim"],
    );
}

// ------------------------------------------------------------------ 6. sealed states

/// The offsets of the kit's header fields (state.rs): magic 16, version 4, GUID (u32 length +
/// bytes), machine state 1, start time 8, tolerance 1 + 8, stop time 1 + 8, time 8.
fn time_offset(bytes: &[u8]) -> usize {
    let guid_len = u32::from_le_bytes(bytes[20..24].try_into().unwrap()) as usize;
    24 + guid_len + 1 + 8 + 9 + 9
}

/// The byte string with its CRC-32 recomputed (a forgery that passes the checksum).
fn reseal(mut b: Vec<u8>) -> Vec<u8> {
    let n = b.len() - 4;
    let crc = crc32fast::hash(&b[..n]);
    b[n..].copy_from_slice(&crc.to_le_bytes());
    b
}

/// The offset of the value of the header entry `name` with type tag `tag`.
fn value_offset(b: &[u8], name: &str, tag: u8) -> usize {
    let mut key = (name.len() as u32).to_le_bytes().to_vec();
    key.extend_from_slice(name.as_bytes());
    key.push(tag);
    b.windows(key.len()).position(|w| w == key.as_slice()).unwrap_or_else(|| panic!("{name} not in the header"))
        + key.len()
}

#[test]
fn serialized_states_are_sealed_against_corruption_and_forgery() {
    let f = Fmu::new("sealed");
    f.init();
    assert!(f.set_real(vr("collective_delta"), 2.0) <= fmi2Warning);
    f.run(0.0, H, 3);
    let s = f.get_state();
    let good = f.serialize(s);
    f.free_state(s);
    let refused = |bytes: &[u8], what: &str| -> String {
        f.clear_log();
        let (st, p) = f.deserialize(bytes);
        assert_eq!(st, fmi2Error, "{what} was accepted");
        assert!(p.is_null());
        let m = f.messages();
        assert!(m.iter().any(|e| e.category == "logStatusError" && e.message.starts_with("fmi2DeSerializeFMUstate: ")));
        m.last().unwrap().message.clone()
    };
    // the good one restores
    let (st, p) = f.deserialize(&good);
    assert_eq!(st, fmi2OK, "{}", f.log_text());
    assert_eq!(f.set_state(p), fmi2OK);
    f.free_state(p);
    // every single bit flip (seeded choice of the bit in each byte)
    let mut rng = Rng(0x1234_5678_9abc_def1);
    for i in 0..good.len() {
        let mut b = good.clone();
        b[i] ^= 1 << rng.below(8);
        refused(&b, &format!("a bit flip in byte {i}"));
    }
    // random multi-byte corruptions
    for k in 0..2000 {
        let mut b = good.clone();
        for _ in 0..1 + rng.below(8) {
            let i = rng.below(b.len());
            b[i] = rng.next() as u8;
        }
        if b != good {
            refused(&b, &format!("corruption {k}"));
        }
    }
    // every truncation and an appended byte
    for n in 0..good.len() {
        refused(&good[..n], &format!("the first {n} bytes"));
    }
    let mut longer = good.clone();
    longer.push(0);
    refused(&longer, "an appended byte");
    // forged headers, resealed with a valid checksum: each contradicts the snapshot or a rule
    let forge = |edit: &dyn Fn(&mut Vec<u8>)| {
        let mut b = good.clone();
        edit(&mut b);
        reseal(b)
    };
    let at = value_offset(&good, "Nr", b'I');
    let m = refused(&forge(&|b| b[at..at + 4].copy_from_slice(&11u32.to_le_bytes())), "Nr 10 -> 11");
    assert!(m.contains("Nr"), "{m}");
    let t_at = time_offset(&good);
    for bad in [-1.0f64, 1e9, f64::NAN] {
        let m = refused(&forge(&|b| b[t_at..t_at + 8].copy_from_slice(&bad.to_le_bytes())), "a forged time");
        assert!(m.contains("communication point"), "{bad}: {m}");
    }
    let c_at = value_offset(&good, "collective_delta", b'R');
    for bad in [1e300f64, 3.0] {
        let m = refused(&forge(&|b| b[c_at..c_at + 8].copy_from_slice(&bad.to_le_bytes())), "a forged input");
        assert!(m.contains("collective_delta") || m.contains("inputs differ"), "{bad}: {m}");
    }
    // the snapshot's trim (in its JSON) is not the trim of its parameters
    let key = b"\"trim_sticks\":{\"collective\":";
    let k = good.windows(key.len()).position(|w| w == key).expect("the trim in the snapshot") + key.len();
    // (the trim is checked against the trim of the parameters where the simulation is built,
    // at fmi2SetFMUstate)
    let (st, p) = f.deserialize(&forge(&|b| b[k] = if b[k] == b'4' { b'3' } else { b'4' }));
    assert_eq!(st, fmi2OK, "{}", f.log_text());
    f.clear_log();
    assert_eq!(f.set_state(p), fmi2Error, "a forged trim was restored");
    f.assert_logged_parts(helielastic::fmi::types::fmi2Error, "logStatusError", &["fmi2SetFMUstate", "trim"]);
    f.free_state(p);
    refused(&forge(&|b| b[24] ^= 1), "another GUID");
    let machine = t_at - 27;
    refused(&forge(&|b| b[machine] = 9), "an unknown machine state");
    refused(&forge(&|b| b[machine] = 1), "`instantiated` with a simulation");
    // an older format version
    refused(&forge(&|b| b[16..20].copy_from_slice(&1u32.to_le_bytes())), "version 1");
}

#[test]
fn free_instance_frees_the_states_left_by_the_importer() {
    // (the heap is counted in tests/alloc.rs; here: states of this and of another instance)
    let f = Fmu::new("left");
    f.init();
    let states: Vec<fmi2FMUstate> = (0..50).map(|_| f.get_state()).collect();
    let (st, copy) = f.deserialize(&f.serialize(states[0]));
    assert_eq!(st, fmi2OK);
    // a state belongs to the instance that made it: another one cannot free it
    let g = Fmu::new("other");
    g.init();
    let mut p = states[1];
    assert_eq!(unsafe { fmi2FreeFMUstate(g.c, &mut p) }, fmi2Error);
    g.assert_logged_parts(helielastic::fmi::types::fmi2Error, "logStatusError", &["another instance"]);
    f.free_state(states[2]);
    let _ = copy;
    drop(f); // frees the 49 + 1 left
}

// ------------------------------------------------------------------ 10. random call sequences

/// Values a master may pass, good and bad.
const REALS: &[f64] = &[
    0.0,
    1.0,
    -1.0,
    5.0,
    49.9,
    50.0,
    50.1,
    99.0,
    100.0,
    -100.0,
    100.0001,
    1e6,
    -1e6,
    1e300,
    -1e300,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e-300,
];
const STEPS: &[f64] = &[1e-300, 1e-9, 1e-3, 0.01, 0.01, 0.01, 0.05, 0.3, 2.0, 1e3, 1e6, 1e300, 0.0, -0.01, f64::NAN];

/// Seeded random call sequences: no call panics, hangs or returns a status outside OK, Warning,
/// Discard and Error; every Discard and Error logs a message; a successful step moves the time
/// by exactly h and leaves finite outputs in their ranges; every state handed out restores.
#[test]
fn random_call_sequences_never_crash_and_keep_the_invariants() {
    let reals: Vec<&variables::Var> = VARIABLES.iter().filter(|v| v.ty == Type::Real).collect();
    let ints: Vec<&variables::Var> = VARIABLES.iter().filter(|v| v.ty == Type::Integer).collect();
    for seed in 1..=6u64 {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ seed);
        let f = Fmu::new("random");
        // a small rotor: many calls in little time
        for (name, x) in [("Nr", 5), ("Nw", 12)] {
            assert_eq!(f.set_integer(vr(name), x), fmi2OK);
        }
        let mut t = 0.0;
        let mut states: Vec<fmi2FMUstate> = vec![];
        for call in 0..160 {
            let before = f.messages().len();
            let what = rng.below(14);
            let status = match what {
                0 => f.setup(rng.pick(&[0.0, 1.0, -5.0, f64::NAN])),
                1 => f.enter(),
                2 => f.exit(),
                3..=5 => {
                    let v = rng.pick(&reals);
                    let x = if rng.below(2) == 0 { rng.pick(REALS) } else { (rng.unit() - 0.5) * 200.0 };
                    f.set_real(v.vr, x)
                }
                6 => {
                    let v = rng.pick(&ints);
                    f.set_integer(v.vr, rng.pick(&[-1, 0, 1, 2, 3, 5, 12, 200, 1000]))
                }
                7..=9 => {
                    let h = rng.pick(STEPS);
                    let st = f.step(t, h);
                    if st == fmi2OK || st == fmi2Warning {
                        t += h;
                        assert_eq!(last_successful_time(&f), (fmi2OK, t), "seed {seed} call {call}");
                        let y = f.outputs(); // finite
                        let pi = std::f64::consts::PI;
                        for (name, lo, hi) in [("collective_pct", 0.0, 100.0), ("pedal_pct", 0.0, 100.0)] {
                            let x = f.get_real(name);
                            assert!((lo..=hi).contains(&x), "{name} = {x}");
                        }
                        let (phi, theta) = (f.get_real("phi"), f.get_real("theta"));
                        assert!(phi > -pi && phi <= pi && theta.abs() <= pi / 2.0);
                        let _ = y;
                    } else if st == fmi2Discard {
                        let (s2, tl) = last_successful_time(&f);
                        assert_eq!(s2, fmi2OK);
                        assert!(tl >= t && tl <= t + h, "seed {seed} call {call}: {tl} outside [{t}, {}]", t + h);
                        t = tl;
                    }
                    st
                }
                10 => {
                    let mut s: fmi2FMUstate = std::ptr::null_mut();
                    let st = unsafe { fmi2GetFMUstate(f.c, &mut s) };
                    if st == fmi2OK {
                        // every state handed out serializes, deserializes and restores
                        let bytes = f.serialize(s);
                        let (st2, copy) = f.deserialize(&bytes);
                        assert_eq!(st2, fmi2OK, "seed {seed} call {call}: {}", f.log_text());
                        assert_eq!(f.set_state(copy), fmi2OK, "seed {seed} call {call}: {}", f.log_text());
                        f.free_state(copy);
                        states.push(s);
                    }
                    st
                }
                11 if !states.is_empty() => {
                    let s = states[rng.below(states.len())];
                    let st = f.set_state(s);
                    if st == fmi2OK {
                        t = last_successful_time(&f).1;
                        if !t.is_finite() {
                            t = 0.0;
                        }
                    }
                    st
                }
                12 => unsafe { fmi2Terminate(f.c) },
                13 => {
                    t = 0.0;
                    unsafe { fmi2Reset(f.c) }
                }
                _ => fmi2OK,
            };
            assert!(
                [fmi2OK, fmi2Warning, fmi2Discard, fmi2Error].contains(&status),
                "seed {seed} call {call}: status {status}"
            );
            if status == fmi2Error || status == fmi2Discard {
                let m = f.messages();
                assert!(m.len() > before && !m.last().unwrap().message.is_empty(), "seed {seed} call {call}: silent");
                assert!(!m.iter().any(|e| e.message.contains("panic")), "seed {seed} call {call}: {}", f.log_text());
            }
            if unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut 0.0) } == fmi2OK {
                t = last_successful_time(&f).1;
            }
        }
        // the states left are freed with the instance
    }
}
