//! Snapshots (issue 11, item 6): a repeat run part way, saved to bytes,
//! loaded and finished ends in the bytes of the uninterrupted run; state ->
//! bytes -> state -> bytes is the identity; a snapshot is refused by a
//! scenario it was not taken from.

use agent_sim::{
    presets, repeat_rng, run_repeat, CheckedScenario, Error, Recorder, Repeat, Scenario, Snapshot,
    SwarmState, Task,
};

fn scenario(preset: &str, steps: u64) -> Scenario {
    let mut s = presets::get(preset).unwrap().scenario;
    s.run.steps = steps;
    s
}

fn bytes(state: &SwarmState) -> Vec<u8> {
    serde_json::to_vec(state).unwrap()
}

/// Repeat `repeat` run to `split`, saved with its record, loaded and
/// finished: the record and the final state.
fn split_run(params: &CheckedScenario, repeat: u32, split: u64) -> (Recorder, SwarmState) {
    let mut rec = Recorder::default();
    let mut first = Repeat::new(params, repeat, &mut rec);
    first.run_until(split, &mut rec);
    assert_eq!(first.state().step, split);
    let saved = first.snapshot_with_record(&rec).to_json();
    drop(first);
    let (second, rec) = Repeat::resume(params, Snapshot::from_json(&saved).unwrap()).unwrap();
    assert_eq!(second.index(), repeat);
    let mut rec = rec.expect("the record was saved");
    let state = second.finish(&mut rec);
    (rec, state)
}

/// Splits repeat `repeat` of `params` at each of `splits`, against one
/// uninterrupted run.
fn assert_resumes_exactly(params: &CheckedScenario, repeat: u32, splits: &[u64]) -> SwarmState {
    let mut whole = Recorder::default();
    let end = run_repeat(params, repeat, &mut whole);
    let name = &params.scenario().name;
    for &split in splits {
        let (rec, state) = split_run(params, repeat, split);
        assert_eq!(rec.series, whole.series, "{name} repeat {repeat} split at {split}: series");
        assert_eq!(
            rec.transitions, whole.transitions,
            "{name} repeat {repeat} split at {split}: transitions"
        );
        assert_eq!(state, end, "{name} repeat {repeat} split at {split}: final state");
        assert_eq!(bytes(&state), bytes(&end), "{name} repeat {repeat} split at {split}: final bytes");
    }
    end
}

#[test]
fn a_resumed_baseline_repeat_ends_in_the_bytes_of_an_uninterrupted_one() {
    for seed in [1, 7, 2024] {
        let mut s = scenario("baseline", 400);
        s.run.seed = seed;
        let params = s.check().unwrap();
        for repeat in [0, 3] {
            let end = assert_resumes_exactly(&params, repeat, &[0, 1, 200, 399, 400]);
            assert!(end.task_changes > 0 && end.nest_deliveries > 0, "the run did something");
        }
    }
}

#[test]
fn a_resumed_kidnap_repeat_ends_in_the_bytes_of_an_uninterrupted_one() {
    let s = scenario("kidnap-1000", 1200);
    assert_eq!(s.events.len(), 1);
    assert_eq!(s.events[0].step, 1000, "the event is inside the shortened run");
    let params = s.check().unwrap();
    for repeat in [0, 1] {
        // Before the event, at it (the event is applied, then saved), just
        // after it, and well after it.
        let end = assert_resumes_exactly(&params, repeat, &[500, 999, 1000, 1001, 1100]);
        assert!(end.removed > 0, "repeat {repeat}: the kidnap removed storers");
        assert!(end.robots.alive.iter().any(|a| !a));
    }
}

#[test]
fn a_resumed_repeat_on_the_parallel_path_ends_in_the_same_bytes() {
    // From 4096 robots the plan phase runs in parallel in the grid's cell
    // order; removed robots then keep stale plans in the stepper, which a
    // fresh stepper must not need. The kidnap is moved into the short run.
    let mut s = scenario("kidnap-1000", 40).density_preserving(4096);
    s.events[0].step = 20;
    let params = s.check().unwrap();
    let end = assert_resumes_exactly(&params, 0, &[19, 20, 21]);
    assert!(end.removed > 0);
}

#[test]
fn a_snapshot_without_its_record_resumes_the_rest_of_the_series() {
    let params = scenario("baseline", 300).check().unwrap();
    let mut whole = Recorder::default();
    let end = run_repeat(&params, 2, &mut whole);
    let mut first = Repeat::new(&params, 2, &mut ());
    first.run_until(120, &mut ());
    let snap = Snapshot::from_json(&first.snapshot().to_json()).unwrap();
    let (second, record) = Repeat::resume(&params, snap).unwrap();
    assert!(record.is_none());
    let mut rest = Recorder::default();
    assert_eq!(bytes(&second.finish(&mut rest)), bytes(&end));
    assert_eq!(rest.series, whole.series[121..]);
    let later: Vec<_> = whole.transitions.iter().filter(|c| c.step > 120).copied().collect();
    assert_eq!(rest.transitions, later);
}

#[test]
fn a_checkpoint_continues_into_a_longer_run() {
    let short = scenario("baseline", 200).check().unwrap();
    let long = scenario("baseline", 500).check().unwrap();
    let mut rec = Recorder::default();
    let mut first = Repeat::new(&short, 1, &mut rec);
    first.run_until(u64::MAX, &mut rec);
    assert!(first.is_finished());
    assert_eq!(first.state().step, 200, "run_until stops at run.steps");
    let saved = first.snapshot_with_record(&rec).to_json();
    let (second, rec) = Repeat::resume(&long, Snapshot::from_json(&saved).unwrap()).unwrap();
    let mut rec = rec.unwrap();
    let state = second.finish(&mut rec);
    let mut whole = Recorder::default();
    let end = run_repeat(&long, 1, &mut whole);
    assert_eq!(rec, whole);
    assert_eq!(bytes(&state), bytes(&end));
}

#[test]
fn the_random_stream_is_part_of_the_snapshot() {
    // Resuming with the stream restarted, instead of the saved one, gives
    // another run: the comparison above can fail.
    let params = scenario("baseline", 300).check().unwrap();
    let mut first = Repeat::new(&params, 0, &mut ());
    first.run_until(150, &mut ());
    let mut snap = first.snapshot();
    let saved = snap.clone();
    snap.rng = repeat_rng(params.scenario().run.seed, 0);
    let (restarted, _) = Repeat::resume(&params, snap).unwrap();
    let (resumed, _) = Repeat::resume(&params, saved).unwrap();
    let end = run_repeat(&params, 0, &mut ());
    assert_eq!(resumed.finish(&mut ()), end);
    assert_ne!(restarted.finish(&mut ()), end);
}

/// Every f64 of the state, as bits (`==` on f64 takes -0.0 for 0.0).
fn float_bits(s: &SwarmState) -> Vec<u64> {
    let r = &s.robots;
    [&r.x, &r.y, &r.dir_x, &r.dir_y, &r.theta, &r.drop_radius, &s.items.x, &s.items.y]
        .into_iter()
        .flat_map(|v| v.iter().map(|f| f.to_bits()))
        .collect()
}

#[test]
fn state_to_bytes_to_state_to_bytes_is_the_identity() {
    for (preset, steps) in [("baseline", 0), ("baseline", 1), ("baseline", 137), ("kidnap-1000", 1050)] {
        let params = scenario(preset, steps.max(1)).check().unwrap();
        let mut repeat = Repeat::new(&params, 5, &mut ());
        repeat.run_until(steps, &mut ());
        let state = repeat.state().clone();
        assert_eq!(state.step, steps);
        let first = bytes(&state);
        let back: SwarmState = serde_json::from_slice(&first).unwrap();
        assert_eq!(back, state, "{preset} at {steps}");
        assert_eq!(float_bits(&back), float_bits(&state), "{preset} at {steps}: f64 bits");
        assert_eq!(bytes(&back), first, "{preset} at {steps}: bytes");
    }
    // Values whose shortest decimal is long or that are signed zeros.
    let params = scenario("baseline", 1).check().unwrap();
    let mut state = run_repeat(&params, 0, &mut ());
    let awkward = [-0.0, 0.1 + 0.2, f64::MIN_POSITIVE, 5e-324, 1.0 - f64::EPSILON, std::f64::consts::PI];
    state.robots.x[..awkward.len()].copy_from_slice(&awkward);
    let back: SwarmState = serde_json::from_slice(&bytes(&state)).unwrap();
    assert_eq!(float_bits(&back), float_bits(&state));
}

#[test]
fn snapshot_to_bytes_to_snapshot_is_the_identity() {
    let params = scenario("kidnap-1000", 1200).check().unwrap();
    let mut rec = Recorder::default();
    let mut repeat = Repeat::new(&params, 3, &mut rec);
    repeat.run_until(1010, &mut rec);
    let snap = repeat.snapshot_with_record(&rec);
    let first = snap.to_json();
    let back = Snapshot::from_json(&first).unwrap();
    assert_eq!(back, snap);
    assert_eq!(back.to_json(), first);
    assert!(back.state.removed > 0);
}

fn baseline_snapshot(steps: u64, at: u64) -> (CheckedScenario, Snapshot) {
    let params = scenario("baseline", steps).check().unwrap();
    let mut rec = Recorder::default();
    let mut repeat = Repeat::new(&params, 0, &mut rec);
    repeat.run_until(at, &mut rec);
    let snap = repeat.snapshot_with_record(&rec);
    (params, snap)
}

fn refusal(params: &CheckedScenario, snap: &Snapshot) -> Error {
    let loaded = Snapshot::from_json(&snap.to_json()).unwrap();
    match Repeat::resume(params, loaded) {
        Ok(_) => panic!("the snapshot was accepted"),
        Err(e) => e,
    }
}

fn assert_mismatch(e: Error, want: &str, in_snapshot: &str, here: &str) {
    match e {
        Error::SnapshotMismatch { field, ref snapshot, ref current } => {
            assert_eq!(field, want, "{e}");
            assert!(snapshot.contains(in_snapshot) && current.contains(here), "{e}");
        }
        other => panic!("expected a mismatch of {want}, got {other:?}"),
    }
}

#[test]
fn a_snapshot_is_refused_by_another_scenario_or_seed() {
    let (_, snap) = baseline_snapshot(100, 50);
    let other = scenario("no-threshold", 100).check().unwrap();
    assert_mismatch(refusal(&other, &snap), "name", "\"baseline\"", "\"no-threshold\"");

    let mut s = scenario("baseline", 100);
    s.run.seed = 99;
    assert_mismatch(refusal(&s.check().unwrap(), &snap), "run.seed", "1", "99");

    // Same name and seed, edited parameters.
    let mut s = scenario("baseline", 100);
    s.swarm.robots = 60;
    assert_mismatch(refusal(&s.check().unwrap(), &snap), "swarm", "robots: 50", "robots: 60");
    let mut s = scenario("baseline", 100);
    s.policy.theta_max += 1.0;
    assert_mismatch(refusal(&s.check().unwrap(), &snap), "policy", "theta_max", "theta_max");
    let mut s = scenario("baseline", 100);
    s.events = presets::get("kidnap-1000").unwrap().scenario.events;
    s.events[0].step = 80;
    assert_mismatch(refusal(&s.check().unwrap(), &snap), "events", "[]", "Kidnap");

    let message = refusal(&other, &snap).to_string();
    assert!(message.contains("another scenario") && message.contains("no-threshold"), "{message}");
}

#[test]
fn a_snapshot_past_the_end_or_out_of_shape_is_refused() {
    let (_, snap) = baseline_snapshot(100, 80);
    let shorter = scenario("baseline", 60).check().unwrap();
    let e = refusal(&shorter, &snap);
    assert!(
        matches!(e, Error::SnapshotState { step: 80, ref what } if what.contains("past the end")),
        "{e:?}"
    );

    let (params, snap) = baseline_snapshot(100, 30);
    let mut cut = snap.clone();
    cut.state.robots.theta.pop();
    let e = refusal(&params, &cut);
    assert!(matches!(e, Error::SnapshotState { ref what, .. } if what.contains("robots.theta")), "{e:?}");

    let mut cut = snap.clone();
    cut.state.items.carrier.push(u32::MAX);
    let e = refusal(&params, &cut);
    assert!(matches!(e, Error::SnapshotState { ref what, .. } if what.contains("items.carrier")), "{e:?}");

    let mut edited = snap.clone();
    edited.state.robots.theta[3] = 1e6;
    let e = refusal(&params, &edited);
    assert!(
        matches!(e, Error::SnapshotState { ref what, .. } if what.contains("robot 3 threshold")),
        "{e:?}"
    );
    // A relay task loads (relay_6 is a task of the longest chain) but is
    // not a task of the two-task arena; a task beyond every chain does not
    // even load (Task reads only known names).
    let mut edited = snap.clone();
    edited.state.robots.task[0] = Task(7);
    let loaded = Snapshot::from_json(&edited.to_json()).unwrap();
    let e = refusal(&params, &loaded);
    assert!(
        matches!(e, Error::SnapshotState { ref what, .. } if what.contains("robot 0 has task 7 outside")),
        "{e:?}"
    );
    edited.state.robots.task[0] = Task(9);
    assert!(matches!(Snapshot::from_json(&edited.to_json()), Err(Error::SnapshotFormat(_))));

    let mut short_record = snap.clone();
    short_record.record.as_mut().unwrap().series.pop();
    let e = refusal(&params, &short_record);
    assert!(matches!(e, Error::SnapshotState { ref what, .. } if what.contains("record")), "{e:?}");

    // The unchanged snapshot is accepted.
    assert!(Repeat::resume(&params, snap).is_ok());
}

#[test]
fn bytes_that_are_not_a_snapshot_are_refused() {
    let (_, snap) = baseline_snapshot(50, 10);
    assert!(matches!(Snapshot::from_json(b"{\"format\": 1}"), Err(Error::SnapshotFormat(_))));
    assert!(matches!(Snapshot::from_json(b"not json"), Err(Error::SnapshotFormat(_))));
    let text = String::from_utf8(snap.to_json()).unwrap();
    assert!(text.starts_with("{\"format\":1,"), "{}", &text[..40]);
    let truncated = &text.as_bytes()[..text.len() / 2];
    assert!(matches!(Snapshot::from_json(truncated), Err(Error::SnapshotFormat(_))));
    let future = text.replacen("{\"format\":1,", "{\"format\":2,", 1);
    let e = Snapshot::from_json(future.as_bytes()).unwrap_err();
    assert!(matches!(e, Error::SnapshotVersion { found: 2, expected: 1 }), "{e:?}");
    let extra = text.replacen("{\"format\":1,", "{\"format\":1,\"stepper\":null,", 1);
    assert!(matches!(Snapshot::from_json(extra.as_bytes()), Err(Error::SnapshotFormat(_))));
}

#[test]
fn a_resumed_chain_repeat_ends_in_the_bytes_of_an_uninterrupted_one() {
    for preset in ["chain-3", "chain-4"] {
        let mut s = scenario(preset, 400);
        // A kidnap of the relays half way, so the split crosses an event.
        s.events.push(agent_sim::Event { step: 200, action: agent_sim::EventAction::Kidnap, task: Task(2) });
        let params = s.check().unwrap();
        let end = assert_resumes_exactly(&params, 1, &[0, 150, 200, 201, 399]);
        assert!(end.removed > 0 && end.nest_deliveries > 0, "{preset}: the run did something");
        // The snapshot itself: bytes -> snapshot -> bytes is the identity,
        // tasks by name, the record in the chain's form.
        let mut rec = Recorder::default();
        let mut repeat = Repeat::new(&params, 1, &mut rec);
        repeat.run_until(250, &mut rec);
        let snap = repeat.snapshot_with_record(&rec);
        let first = snap.to_json();
        let back = Snapshot::from_json(&first).unwrap();
        assert_eq!(back, snap);
        assert_eq!(back.to_json(), first);
        let text = String::from_utf8(first).unwrap();
        assert!(text.contains("\"relay_1\"") && text.contains("\"caches\":["), "{preset}");
        // Another arena refuses it.
        let two = scenario("baseline", 400).check().unwrap();
        let e = Repeat::resume(&two, back).unwrap_err();
        assert!(matches!(e, Error::SnapshotMismatch { .. }), "{e:?}");
    }
}
