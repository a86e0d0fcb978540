//! The response threshold rule (Section II-B): task selection (Eq 4, Eq 18),
//! threshold regulation (Eq 6, Eq 19) and the decision that turns a
//! probability into a task change.
//!
//! Every decision is about one cache ring and the two tasks that meet
//! there: the *outer* task, which drops its items in the ring, and the
//! *inner* task, which picks them up (harvesting and storing at the paper's
//! one cache ring; task k-1 and task k at cache k of a chain). Eq 4 gives
//! the probability P of the inner task from that ring's demand and the
//! robot's threshold for it; the outer task's is 1 - P ("only one threshold
//! for the storing task is needed", Section IV-B, per ring).

use crate::params::{Decision, Policy, PolicyKind};

/// What a robot's camera reports when it decides about a cache ring
/// (Section IV-B): the task demand d (items lying in that ring that it
/// sees) and the number n of robots of the ring's inner task that it sees
/// (itself excluded): storers at the paper's cache ring.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Observation {
    /// d: items seen lying in the cache ring.
    pub demand: u32,
    /// n: robots of the ring's inner task seen (storers for two tasks).
    pub workers: u32,
}

/// Eq 4: the probability of responding to a task,
/// $P = 1 / (1 + e^{-(d - \theta)/\tau})$.
#[inline]
pub fn response_probability(d: f64, theta: f64, tau: f64) -> f64 {
    1.0 / (1.0 + (-(d - theta) / tau).exp())
}

/// Eq 6: $\theta \leftarrow \theta - \eta (d - n)$, clamped to
/// $[\theta_{min}, \theta_{max}]$.
#[inline]
pub fn update_threshold(theta: f64, d: f64, n: f64, eta: f64, theta_min: f64, theta_max: f64) -> f64 {
    (theta - eta * (d - n)).clamp(theta_min, theta_max)
}

/// The outcome of one decision: the new threshold and the probability P of
/// the ring's inner task (Eq 4 or Eq 18): P_s at the paper's cache ring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Response {
    /// The robot's threshold for the ring after the update.
    pub theta: f64,
    /// P of the ring's inner task (storing for two tasks).
    pub p_inner: f64,
}

/// Updates the robot's threshold for a cache ring and computes P of the
/// ring's inner task.
///
/// - `threshold`: Eq 6 then Eq 4 with d and n from the camera.
/// - `no-threshold`: Eq 18, P = sigma((d - n)/tau); theta is unchanged.
/// - `known-target`: Eq 19, theta <- theta - eta (n_bar - n) with n the
///   inner task's robots in the whole cache ring, then Eq 4.
pub fn respond(policy: &Policy, theta: f64, obs: Observation, known_target: f64) -> Response {
    let d = f64::from(obs.demand);
    let n = f64::from(obs.workers);
    match policy.kind {
        PolicyKind::Threshold => {
            let theta = update_threshold(theta, d, n, policy.eta, policy.theta_min, policy.theta_max);
            Response { theta, p_inner: response_probability(d, theta, policy.tau) }
        }
        PolicyKind::NoThreshold => Response { theta, p_inner: response_probability(d, n, policy.tau) },
        PolicyKind::KnownTarget => {
            let theta =
                update_threshold(theta, known_target, n, policy.eta, policy.theta_min, policy.theta_max);
            Response { theta, p_inner: response_probability(d, theta, policy.tau) }
        }
    }
}

/// Whether a robot switches to the other task of the ring, given P of the
/// inner task, whether the robot does the inner task (`inner`), and a
/// uniform number `u` in [0, 1) (used only by the probabilistic reading).
///
/// The outer task's probability is 1 - P (two tasks: P_h = 1 - P_s).
/// - `probabilistic`: an outer-task robot (a harvester) switches with
///   probability P, an inner-task robot (a storer) with probability 1 - P.
/// - `argmax`: the robot switches when the other task's P is the larger.
#[inline]
pub fn switches(decision: Decision, inner: bool, p_inner: f64, u: f64) -> bool {
    let p_other = if inner { 1.0 - p_inner } else { p_inner };
    match decision {
        Decision::Probabilistic => u < p_other,
        Decision::Argmax => p_other > 1.0 - p_other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq4_matches_hand_computed_values() {
        assert_eq!(response_probability(5.0, 5.0, 1.0), 0.5);
        // 1 / (1 + e^-2) = 0.8807970779778823
        assert!((response_probability(3.0, 1.0, 1.0) - 0.880_797_077_977_882_3).abs() < 1e-15);
        // tau = 2 halves the slope: 1 / (1 + e^-1)
        assert!((response_probability(3.0, 1.0, 2.0) - 0.731_058_578_630_004_9).abs() < 1e-15);
        assert!(response_probability(0.0, 50.0, 1.0) < 1e-21);
    }

    #[test]
    fn eq6_moves_against_the_excess_demand_and_clamps() {
        assert_eq!(update_threshold(10.0, 7.0, 3.0, 1.0, 1.0, 50.0), 6.0);
        assert_eq!(update_threshold(10.0, 3.0, 7.0, 1.0, 1.0, 50.0), 14.0);
        assert_eq!(update_threshold(10.0, 3.0, 7.0, 0.5, 1.0, 50.0), 12.0);
        assert_eq!(update_threshold(2.0, 9.0, 0.0, 1.0, 1.0, 50.0), 1.0);
        assert_eq!(update_threshold(48.0, 0.0, 9.0, 1.0, 1.0, 50.0), 50.0);
    }

    #[test]
    fn respond_follows_each_policy() {
        let policy = Policy::default();
        let obs = Observation { demand: 6, workers: 2 };
        let r = respond(&policy, 10.0, obs, 0.0);
        assert_eq!(r.theta, 6.0);
        assert_eq!(r.p_inner, 0.5);
        let nt = Policy { kind: PolicyKind::NoThreshold, ..Policy::default() };
        let r = respond(&nt, 10.0, obs, 0.0);
        assert_eq!(r.theta, 10.0);
        assert!((r.p_inner - 1.0 / (1.0 + (-4.0f64).exp())).abs() < 1e-15);
        let kt = Policy { kind: PolicyKind::KnownTarget, ..Policy::default() };
        let r = respond(&kt, 10.0, obs, 18.75);
        assert_eq!(r.theta, 1.0); // 10 - (18.75 - 2) clamps to theta_min
        assert!((r.p_inner - response_probability(6.0, 1.0, 1.0)).abs() < 1e-15);
    }

    proptest::proptest! {
        /// Eq 15-17's design rule, as Eq 6 realises it with d and n for the
        /// storing task (Eq 15: x_s / x_bar_s ~ n / d): more demand than
        /// storers lowers theta (k_hs up), fewer raises it (k_sh up), and
        /// after the update P_s rises with d and falls with n.
        #[test]
        fn eq17_design_rule_signs(theta in 1.0f64..=50.0, d in 0u32..60, n in 0u32..60) {
            let policy = Policy::default();
            let at = |d: u32, n: u32| respond(&policy, theta, Observation { demand: d, workers: n }, 0.0);
            let r = at(d, n);
            if d > n {
                proptest::prop_assert!(r.theta <= theta);
            } else if d < n {
                proptest::prop_assert!(r.theta >= theta);
            } else {
                proptest::prop_assert_eq!(r.theta, theta);
            }
            proptest::prop_assert!(at(d + 1, n).p_inner >= r.p_inner);
            proptest::prop_assert!(at(d, n + 1).p_inner <= r.p_inner);
        }
    }

    #[test]
    fn decisions_read_p_of_the_other_task() {
        use Decision::*;
        // The outer task (harvesting) reads P, the inner (storing) 1 - P.
        assert!(switches(Probabilistic, false, 0.7, 0.69));
        assert!(!switches(Probabilistic, false, 0.7, 0.71));
        assert!(switches(Probabilistic, true, 0.7, 0.29));
        assert!(!switches(Probabilistic, true, 0.7, 0.31));
        assert!(switches(Argmax, false, 0.51, 0.99));
        assert!(!switches(Argmax, false, 0.5, 0.0));
        assert!(switches(Argmax, true, 0.49, 0.99));
        assert!(!switches(Argmax, true, 0.5, 0.0));
    }
}
