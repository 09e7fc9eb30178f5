//! The four-lane evaluations (`Plant::rhs_lanes`, `Plant::output_derivatives_and_normal_form_lanes`,
//! `trig::sin_lanes`, `trig::cos_lanes`) give in every lane exactly the bits of the one-state
//! call: the runner's results must not depend on whether it integrated agents in lanes.

use std::sync::Arc;

use proptest::prelude::*;
use synctrack_plant::{ChainOfIntegrators, LANES, Lanes, Plant, V4, XCell50, XCell50Params, trig};

/// `x[i][lane]` from four states.
fn transpose<const N: usize>(states: &[[f64; N]; LANES]) -> [Lanes; N] {
    let mut x = [[0.0; LANES]; N];
    for (l, s) in states.iter().enumerate() {
        for i in 0..N {
            x[i][l] = s[i];
        }
    }
    x
}

/// Every lane of both lane methods against the one-state calls, bit for bit.
fn assert_lanes_match<P: Plant, const N: usize>(plant: &P, states: &[[f64; N]; LANES], v: Lanes) {
    let x = transpose(states);
    let mut dx = [[0.0; LANES]; N];
    plant.rhs_lanes(&x, &v, &mut dx);
    let rho = plant.relative_degree();
    let mut outs = vec![[0.0; LANES]; rho];
    let (b, g) = plant.output_derivatives_and_normal_form_lanes(&x, &mut outs);
    for (l, s) in states.iter().enumerate() {
        let mut want = [0.0; N];
        plant.rhs(s, v[l], &mut want);
        for i in 0..N {
            assert_eq!(
                dx[i][l].to_bits(),
                want[i].to_bits(),
                "rhs lane {l} entry {i}: {s:?}"
            );
        }
        let mut out = vec![0.0; rho];
        let (bw, gw) = plant.output_derivatives_and_normal_form(s, &mut out);
        assert_eq!(b[l].to_bits(), bw.to_bits(), "b lane {l}: {s:?}");
        assert_eq!(g[l].to_bits(), gw.to_bits(), "g lane {l}: {s:?}");
        for m in 0..rho {
            assert_eq!(
                outs[m][l].to_bits(),
                out[m].to_bits(),
                "y^({m}) lane {l}: {s:?}"
            );
        }
    }
}

fn xcell_state() -> impl Strategy<Value = [f64; 5]> {
    // Around the paper's trim (altitude, climb rate, rotor speed, pitch, pitch rate); the
    // pitch reaches past π/4 and down to 0, outside the small-angle kernel, so the lanes'
    // fallback to one lane at a time is exercised too.
    (
        0.0f64..20.0,
        -3.0f64..3.0,
        80.0f64..110.0,
        -0.1f64..0.9,
        -2.0f64..2.0,
    )
        .prop_map(|(a, b, c, d, e)| [a, b, c, d, e])
}

proptest! {
    #[test]
    fn xcell_lanes_are_the_one_state_calls_bit_for_bit(
        s0 in xcell_state(), s1 in xcell_state(), s2 in xcell_state(), s3 in xcell_state(),
        v in prop::array::uniform4(-400.0f64..400.0),
    ) {
        let plant = XCell50::nominal().unwrap();
        assert_lanes_match(&plant, &[s0, s1, s2, s3], v);
        assert_lanes_match(&Arc::new(plant), &[s0, s1, s2, s3], v);
    }

    /// A plant without lanes of its own takes the defaults, lane by lane.
    #[test]
    fn default_lanes_are_the_one_state_calls(
        s in prop::array::uniform4(prop::array::uniform3(-5.0f64..5.0)),
        v in prop::array::uniform4(-10.0f64..10.0),
    ) {
        let plant = ChainOfIntegrators::constant(3, 2.0, 0.5).unwrap();
        prop_assert!(!plant.has_lanes());
        assert_lanes_match(&plant, &s, v);
    }

    #[test]
    fn sin_and_cos_lanes_are_sin_and_cos(x in prop::array::uniform4(-1.2f64..1.2)) {
        let (s, c) = (trig::sin_lanes(V4::new(x)).to_array(), trig::cos_lanes(V4::new(x)).to_array());
        for l in 0..LANES {
            prop_assert_eq!(s[l].to_bits(), trig::sin(x[l]).to_bits(), "sin {}", x[l]);
            prop_assert_eq!(c[l].to_bits(), trig::cos(x[l]).to_bits(), "cos {}", x[l]);
        }
    }
}

/// All four lanes inside the kernel's range, then one lane each at the edges (zero, tiny,
/// π/4 and just beyond, NaN): the kernel path and the fallback both give the scalar bits.
#[test]
fn sin_and_cos_lanes_at_the_kernel_edges() {
    let pi4 = std::f64::consts::FRAC_PI_4;
    let edge = [0.0, -0.0, 1e-9, pi4, pi4.next_up(), -pi4, f64::NAN, 0.3];
    for &e in &edge {
        let x = [0.22, e, -0.5, 0.61];
        let (s, c) = (
            trig::sin_lanes(V4::new(x)).to_array(),
            trig::cos_lanes(V4::new(x)).to_array(),
        );
        for l in 0..LANES {
            assert_eq!(s[l].to_bits(), trig::sin(x[l]).to_bits(), "sin {}", x[l]);
            assert_eq!(c[l].to_bits(), trig::cos(x[l]).to_bits(), "cos {}", x[l]);
        }
    }
}

#[test]
fn lanes_are_shared_by_equal_airframes_and_by_one_shared_allocation() {
    let a = XCell50::nominal().unwrap();
    let heavier = XCell50Params {
        throttle_pitch: Some(0.25),
        ..XCell50Params::default()
    }
    .validate()
    .unwrap();
    assert!(a.has_lanes() && a.shares_lanes_with(&a.clone()));
    assert!(!a.shares_lanes_with(&heavier));
    let shared = Arc::new(a.clone());
    assert!(shared.shares_lanes_with(&shared.clone()));
    // Arcs compare the allocation, not the parameters: a second copy runs alone.
    assert!(!shared.shares_lanes_with(&Arc::new(a)));
    let chain = ChainOfIntegrators::constant(2, 0.0, 1.0).unwrap();
    assert!(!chain.shares_lanes_with(&chain.clone()));
}

/// An entry of a state near or past the X-Cell 50's envelope (defaults: altitude
/// [−100, 1000], |climb rate| ≤ 50, rotor speed (0, 200], pitch [0.02, 0.6], |pitch rate| ≤
/// 100): mostly inside, sometimes just outside, sometimes exactly on a bound, NaN or ±∞.
fn entry(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => lo..hi,
        1 => (lo - 1.0)..(hi + 1.0),
        1 => prop_oneof![
            Just(lo),
            Just(hi),
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(f64::NEG_INFINITY)
        ],
    ]
}

fn state_near_the_envelope() -> impl Strategy<Value = [f64; 5]> {
    (
        entry(-100.0, 1000.0),
        entry(-50.0, 50.0),
        entry(0.0, 200.0),
        entry(0.02, 0.6),
        entry(-100.0, 100.0),
    )
        .prop_map(|(a, b, c, d, e)| [a, b, c, d, e])
}

proptest! {
    /// `envelope_holds_lanes` is `true` exactly when every lane's state is inside
    /// (`envelope_violation` is `None` for each) — for the X-Cell 50's own test, through an
    /// `Arc`, and for the default on a plant without lanes.
    #[test]
    fn envelope_in_lanes_is_every_lane_inside(
        s0 in state_near_the_envelope(), s1 in state_near_the_envelope(),
        s2 in state_near_the_envelope(), s3 in state_near_the_envelope(),
        c in prop::array::uniform4(prop::array::uniform3(prop_oneof![
            9 => -5.0f64..5.0, 1 => Just(f64::NAN), 1 => Just(f64::INFINITY)
        ])),
    ) {
        let plant = XCell50::nominal().unwrap();
        let states = [s0, s1, s2, s3];
        let inside = states.iter().all(|s| plant.envelope_violation(s).is_none());
        // The envelope's documented bounds, written out here (the plant's one-state and lane
        // tests share one predicate, so this is what checks that predicate itself).
        let e = plant.envelope();
        let by_hand = states.iter().all(|z| {
            z.iter().all(|v| v.is_finite())
                && z[0] >= e.altitude_min
                && z[0] <= e.altitude_max
                && z[1].abs() <= e.vertical_speed_max
                && z[2] > e.rotor_speed_min
                && z[2] <= e.rotor_speed_max
                && z[3] >= e.pitch_min
                && z[3] <= e.pitch_max
                && z[4].abs() <= e.pitch_rate_max
        });
        prop_assert_eq!(inside, by_hand, "{:?}", states);
        let x = transpose(&states);
        prop_assert_eq!(plant.envelope_holds_lanes(&x), inside, "{:?}", states);
        prop_assert_eq!(Arc::new(plant).envelope_holds_lanes(&x), inside);
        let chain = ChainOfIntegrators::constant(3, 2.0, 0.5).unwrap();
        let finite = c.iter().all(|s| chain.envelope_violation(s).is_none());
        prop_assert_eq!(chain.envelope_holds_lanes(&transpose(&c)), finite, "{:?}", c);
    }
}

/// A state with the wrong number of entries is never reported inside (the contract allows
/// `false` always; `true` would skip the runner's own check).
#[test]
fn envelope_in_lanes_of_a_wrong_length_is_false() {
    let plant = XCell50::nominal().unwrap();
    assert!(!plant.envelope_holds_lanes(&[[0.22; LANES]; 4]));
    assert!(
        !ChainOfIntegrators::constant(9, 0.0, 1.0)
            .unwrap()
            .envelope_holds_lanes(&[[0.0; LANES]; 9])
    );
}

#[test]
fn all_finite_in_lanes() {
    use synctrack_plant::all_finite_lanes;
    assert!(all_finite_lanes(&[[1.0, -2.0, 0.0, 1e308], [-0.0; LANES]]));
    assert!(all_finite_lanes(&[]));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for l in 0..LANES {
            let mut x = [[1.0; LANES]; 3];
            x[2][l] = bad;
            assert!(!all_finite_lanes(&x), "{bad} in lane {l}");
        }
    }
}
