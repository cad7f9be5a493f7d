//! Section 4 of the paper, worked through: the electrohydraulic pump drive.
//!
//! The paper gives only totals: P_RMS,I = 0.63 kW, P_MAX,I = 4.59 kW, P_RMS,C = 7.74 kW and
//! P_RMS = 8.37 kW (eq. 12). The fixture below is a plausible consumer set that reproduces them.

use motorsizer::PhysicsError;
use motorsizer::duty;
use motorsizer::hydraulic::{
    Consumer, ConsumerLoad, HydraulicScenario, Pulse, Selection, consumer_rms_w, size,
    summed_profile,
};
use proptest::prelude::*;

fn continuous(name: &str, power_kw: f64) -> Consumer {
    Consumer {
        name: name.into(),
        load: ConsumerLoad::Continuous {
            power_w: power_kw * 1e3,
        },
    }
}

/// (start_s, duration_s, power_kw) pulses.
fn intermittent(name: &str, pulses: &[(f64, f64, f64)]) -> Consumer {
    Consumer {
        name: name.into(),
        load: ConsumerLoad::Intermittent {
            pulses: pulses
                .iter()
                .map(|&(start_s, duration_s, power_kw)| Pulse {
                    start_s,
                    duration_s,
                    power_w: power_kw * 1e3,
                })
                .collect(),
        },
    }
}

/// Worst-case hopper-emptying cycle of 800 s while cleaning. At t = 100 s the driver lifts the
/// hopper and, at the same moment, raises the side brushes and the suction mouth into transport
/// position: the three pulses overlap to the 4.59 kW peak. The door opens, the hopper tips and
/// tips back, the door closes, and the brushes and suction mouth are lowered again.
fn sweeper_scenario() -> HydraulicScenario {
    HydraulicScenario {
        name: "hybrid sweeper, cleaning with one hopper emptying".into(),
        period_s: 800.0,
        consumers: vec![
            continuous("main brush", 3.20),
            continuous("side brush left", 1.10),
            continuous("side brush right", 1.10),
            continuous("water pump", 0.90),
            continuous("power steering", 0.80),
            continuous("oil cooler fan", 0.64),
            intermittent("hopper lift", &[(100.0, 8.0, 3.20)]),
            intermittent("hopper tip", &[(110.0, 5.0, 1.40), (130.0, 5.0, 0.95)]),
            intermittent("hopper door", &[(108.0, 2.0, 0.80), (135.0, 2.0, 0.80)]),
            intermittent("side brush tilt", &[(100.0, 3.0, 0.59), (140.0, 3.0, 0.59)]),
            intermittent(
                "suction mouth lift",
                &[(100.0, 3.0, 0.80), (140.0, 3.0, 0.80)],
            ),
        ],
    }
}

#[test]
fn section_4_1_figures_are_reproduced() {
    let s = size(&sweeper_scenario()).unwrap();
    let kw = |w: f64| w / 1e3;
    assert!(
        (kw(s.p_rms_intermittent_w) - 0.63).abs() < 0.005,
        "{}",
        s.p_rms_intermittent_w
    );
    assert!(
        (kw(s.p_peak_intermittent_w) - 4.59).abs() < 0.005,
        "{}",
        s.p_peak_intermittent_w
    );
    assert!(
        (kw(s.p_rms_continuous_w) - 7.74).abs() < 0.005,
        "{}",
        s.p_rms_continuous_w
    );
    assert!(
        (kw(s.p_rms_total_w) - 8.37).abs() < 0.005,
        "{}",
        s.p_rms_total_w
    );
    // Eq. (12): total = continuous + Σ intermittent RMS.
    assert!((s.p_rms_total_w - s.p_rms_continuous_w - s.p_rms_intermittent_w).abs() < 1e-9);
    // Peak of everything: all continuous drives plus the intermittent peak.
    assert!((s.p_peak_total_w - s.p_rms_continuous_w - s.p_peak_intermittent_w).abs() < 1e-9);
}

#[test]
fn eq12_sum_is_an_upper_bound_on_the_true_rms() {
    let s = size(&sweeper_scenario()).unwrap();
    assert!(s.p_rms_of_sum_w <= s.p_rms_total_w);
    assert!(s.p_rms_of_intermittent_sum_w <= s.p_rms_intermittent_w);
    // Here (hand calculation) the true RMS of the summed profile is
    // sqrt(7.74² + 2·7.74·E/T + Σ Tⱼ·Pⱼ²/T) = 7.812 kW, 0.56 kW below eq. (12); that of the
    // intermittent drives alone is 0.414 kW against eq. (12)'s 0.631 kW.
    assert!(
        (s.p_rms_of_sum_w / 1e3 - 7.8118).abs() < 5e-4,
        "{}",
        s.p_rms_of_sum_w
    );
    assert!((s.p_rms_of_intermittent_sum_w / 1e3 - 0.4139).abs() < 5e-4);
}

#[test]
fn per_consumer_values_follow_eq6() {
    let scenario = sweeper_scenario();
    let s = size(&scenario).unwrap();
    assert_eq!(s.per_consumer.len(), scenario.consumers.len());
    let lift = s
        .per_consumer
        .iter()
        .find(|c| c.name == "hopper lift")
        .unwrap();
    // 3.2 kW for 8 s of 800 s: 3.2·sqrt(0.01) = 0.32 kW.
    assert!((lift.rms_w - 320.0).abs() < 1e-9 && (lift.peak_w - 3200.0).abs() < 1e-9);
    let brush = s
        .per_consumer
        .iter()
        .find(|c| c.name == "main brush")
        .unwrap();
    assert!(brush.continuous && (brush.rms_w - 3200.0).abs() < 1e-9);
}

#[test]
fn summed_profile_keeps_energy_and_covers_the_period() {
    let scenario = sweeper_scenario();
    let profile = summed_profile(&scenario, Selection::All).unwrap();
    let total_s: f64 = profile.iter().map(|s| s.duration_s).sum();
    assert!((total_s - scenario.period_s).abs() < 1e-9);
    let mut energy_j = 0.0;
    for c in &scenario.consumers {
        energy_j += match &c.load {
            ConsumerLoad::Continuous { power_w } => power_w * scenario.period_s,
            ConsumerLoad::Intermittent { pulses } => {
                pulses.iter().map(|p| p.power_w * p.duration_s).sum()
            }
        };
    }
    let mean_w = duty::mean(&profile).unwrap();
    assert!((mean_w * scenario.period_s - energy_j).abs() < 1e-6 * energy_j);
}

#[test]
fn analytic_fixtures() {
    // Continuous: RMS = power. One pulse P for d of T: P·sqrt(d/T).
    assert!((consumer_rms_w(&continuous("c", 2.0), 10.0).unwrap() - 2000.0).abs() < 1e-9);
    let p = intermittent("p", &[(3.0, 4.0, 5.0)]);
    assert!((consumer_rms_w(&p, 16.0).unwrap() - 5000.0 * 0.5).abs() < 1e-9);
    // Identical simultaneous pulses: Minkowski holds with equality.
    let same = HydraulicScenario {
        name: "same".into(),
        period_s: 16.0,
        consumers: vec![p.clone(), intermittent("q", &[(3.0, 4.0, 5.0)])],
    };
    let s = size(&same).unwrap();
    assert!((s.p_rms_of_sum_w - s.p_rms_total_w).abs() < 1e-9);
    // Disjoint pulses: squares add, RMS of the sum = sqrt(Σ RMS²).
    let disjoint = HydraulicScenario {
        name: "disjoint".into(),
        period_s: 16.0,
        consumers: vec![p, intermittent("q", &[(8.0, 4.0, 5.0)])],
    };
    let s = size(&disjoint).unwrap();
    assert!((s.p_rms_of_sum_w - 2500.0 * 2f64.sqrt()).abs() < 1e-9);
    assert!((s.p_peak_total_w - 5000.0).abs() < 1e-9);
}

#[test]
fn bad_scenarios_are_errors_not_panics() {
    let base = sweeper_scenario();
    let with = |c: Consumer| {
        let mut s = base.clone();
        s.consumers.push(c);
        s
    };
    let cases = [
        HydraulicScenario {
            period_s: 0.0,
            ..base.clone()
        },
        HydraulicScenario {
            period_s: f64::NAN,
            ..base.clone()
        },
        with(continuous(" ", 1.0)),
        with(continuous("neg", -1.0)),
        with(intermittent("late", &[(799.0, 2.0, 1.0)])),
        with(intermittent("early", &[(-1.0, 2.0, 1.0)])),
        with(intermittent("empty pulse", &[(1.0, 0.0, 1.0)])),
        with(intermittent(
            "overlap",
            &[(10.0, 5.0, 1.0), (12.0, 5.0, 1.0)],
        )),
        with(intermittent("nan", &[(10.0, 5.0, f64::NAN)])),
    ];
    for scenario in &cases {
        assert!(
            matches!(size(scenario), Err(PhysicsError::Invalid { .. })),
            "{scenario:?}"
        );
    }
}

fn arb_scenario() -> impl Strategy<Value = HydraulicScenario> {
    let pulse = (0.0..90.0f64, 0.1..10.0f64, 0.0..5.0f64);
    let consumer = prop_oneof![
        (0.0..5.0f64).prop_map(|p| continuous("c", p)),
        // Pulses of one consumer in separate 100 s slots so they never overlap.
        prop::collection::vec(pulse, 0..5).prop_map(|ps| {
            let ps: Vec<_> = ps
                .iter()
                .enumerate()
                .map(|(i, &(s, d, p))| (100.0 * i as f64 + s, d, p))
                .collect();
            intermittent("i", &ps)
        }),
    ];
    prop::collection::vec(consumer, 1..6).prop_map(|consumers| HydraulicScenario {
        name: "random".into(),
        period_s: 500.0,
        consumers,
    })
}

proptest! {
    #[test]
    fn minkowski_rms_of_sum_never_exceeds_eq12(s in arb_scenario()) {
        let r = size(&s).unwrap();
        prop_assert!(r.p_rms_of_sum_w <= r.p_rms_total_w * (1.0 + 1e-12) + 1e-9);
        prop_assert!(r.p_rms_of_intermittent_sum_w <= r.p_rms_intermittent_w * (1.0 + 1e-12) + 1e-9);
        let peaks: f64 = r.per_consumer.iter().map(|c| c.peak_w).sum();
        prop_assert!(r.p_peak_total_w <= peaks * (1.0 + 1e-12) + 1e-9);
        prop_assert!(r.p_peak_total_w + 1e-9 >= r.p_rms_of_sum_w);
    }
}
