//! The primitive laws: outputs that start where asked, join exactly, carry their labels, are
//! reproducible and obey every rule of the validator but collisions (primitives plan in empty
//! space).

use super::*;

/// What [`check_primitive`] tried.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PrimitiveReport {
    /// Pairs (from, towards) tried.
    pub attempts: usize,
    /// Pairs the primitive called useful, each propagated and checked.
    pub useful: usize,
    /// Propagations that returned a motion.
    pub moved: usize,
    /// Propagations that reached their target.
    pub reached: usize,
}

/// Checks the primitive's contract: from start-like configurations (the problem's start and
/// the ends of earlier propagations of the problem's primitives, so that a primitive useful
/// only after another, such as a carry after a pickup, is reached) towards random targets
/// (the sampler's samples completed with the start-like configuration, and that configuration
/// with the robot or one object redrawn), propagates wherever the primitive is useful until
/// `cases` useful pairs are checked or [`ATTEMPTS_PER_CASE`] × `cases` pairs were tried. Every
/// motion it returns starts exactly at `from`; its segments join exactly; each is labelled
/// with the primitive's name, or is a free segment labelled with a transit primitive the
/// problem has (a nested transit), so the plan can be replayed; a transit primitive makes only
/// free segments; the validator accepts the motion with collisions off (primitives plan in
/// empty space) and without start or goal conditions ([`validate_motion`]); `reached` means
/// the motion ends exactly at the target (every coordinate equal; with no motion, that `from`
/// is the target); and propagating again from the same generator state gives the same result.
///
/// The report says how often the primitive was useful and moved; a caller that wants the
/// primitive exercised checks `moved > 0`.
pub fn check_primitive(
    primitive: &dyn Primitive,
    problem: &Problem,
    sampler: &dyn Sampler,
    rng: &mut Rng,
    cases: usize,
) -> Result<PrimitiveReport, String> {
    let name = primitive.name();
    let mut report = PrimitiveReport::default();
    let mut pool = vec![problem.start.clone()];
    let empty_space = ValidationOptions {
        check_collisions: false,
        ..ValidationOptions::default()
    };
    while report.useful < cases && report.attempts < cases * ATTEMPTS_PER_CASE {
        report.attempts += 1;
        let from = pool[rng.random_range(0..pool.len())].clone();
        let towards = target(problem, sampler, &from, rng);
        let end = if primitive.is_useful(&from, &towards, problem) {
            report.useful += 1;
            let mut replay = rng.clone();
            let p = primitive.propagate(&from, &towards, &mut PropagateCtx::new(problem, rng));
            check_propagation(primitive, problem, &from, &towards, &p, &empty_space).map_err(
                |e| format!("primitive `{name}`: {e}, from {from:?} towards {towards:?}"),
            )?;
            let again = primitive.propagate(
                &from,
                &towards,
                &mut PropagateCtx::new(problem, &mut replay),
            );
            if again != p {
                return Err(format!(
                    "primitive `{name}`: propagating twice from the same generator state gives \
                     different motions, from {from:?} towards {towards:?}"
                ));
            }
            report.moved += usize::from(!p.segments.is_empty());
            report.reached += usize::from(p.reached);
            p.segments.last().map(|s| s.end().clone())
        } else {
            // Grow the pool through another primitive; its own check judges its output, here
            // only a valid one is kept.
            let mut order: Vec<&dyn Primitive> = problem.primitives.iter().map(|p| &**p).collect();
            for k in (1..order.len()).rev() {
                order.swap(k, rng.random_range(0..=k));
            }
            order
                .into_iter()
                .find(|p| p.is_useful(&from, &towards, problem))
                .and_then(|other| {
                    let p = other.propagate(&from, &towards, &mut PropagateCtx::new(problem, rng));
                    check_propagation(other, problem, &from, &towards, &p, &empty_space)
                        .ok()
                        .and_then(|()| p.segments.last().map(|s| s.end().clone()))
                })
        };
        if let Some(end) = end {
            if pool.len() < POOL_CAPACITY {
                pool.push(end);
            } else {
                let k = rng.random_range(0..POOL_CAPACITY);
                pool[k] = end;
            }
        }
    }
    Ok(report)
}

/// A random target from `from`: a sample completed with `from`, or `from` with the robot or
/// one object redrawn by the sampler.
fn target(problem: &Problem, sampler: &dyn Sampler, from: &Config, rng: &mut Rng) -> Config {
    let n = problem.objects.len();
    match rng.random_range(0..3) {
        0 => sample_for(sampler, problem, root(rng), rng).complete(from),
        1 if n > 0 => {
            let mut c = from.clone();
            let i = rng.random_range(0..n);
            c.objects[i] = sampler.object_pose(problem, i, rng);
            c
        }
        _ => Config {
            robot: sampler.robot(problem, rng),
            objects: from.objects.clone(),
        },
    }
}

/// The laws of one propagation of `primitive` from `from` towards `towards`.
fn check_propagation(
    primitive: &dyn Primitive,
    problem: &Problem,
    from: &Config,
    towards: &Config,
    p: &Propagation,
    opts: &ValidationOptions,
) -> Result<(), String> {
    let Some(first) = p.segments.first() else {
        if p.reached && !from.approx_eq(towards, 0.0) {
            return Err(format!(
                "reports the target reached with no motion, {:e} away from it",
                from.max_delta(towards)
            ));
        }
        return Ok(());
    };
    let name = primitive.name();
    let transit_named = |label: &str| {
        problem
            .primitive(label)
            .is_some_and(|q| q.kind() == PrimitiveKind::Transit)
    };
    let kinds = &problem.contact_kinds;
    let declared = primitive.contact_kinds();
    for (k, s) in p.segments.iter().enumerate() {
        let own = s.primitive == name;
        let contact = kinds.name(s.contact.kind);
        let nested_transit = s.contact.is_free() && transit_named(&s.primitive);
        if !(own || nested_transit) {
            return Err(format!(
                "segment {k} is labelled `{}` (contact `{contact}`), neither its own name nor \
                 a transit primitive of the problem",
                s.primitive
            ));
        }
        if !s.contact.is_free() && !declared.contains(&contact) {
            return Err(format!(
                "segment {k} is in contact `{contact}`, which the primitive does not declare \
                 (Primitive::contact_kinds: {declared:?})"
            ));
        }
        let moves = kinds.get(s.contact.kind).is_some_and(|c| c.moves_object());
        if primitive.kind() == PrimitiveKind::Transit && moves {
            return Err(format!(
                "a transit primitive made segment {k} in contact `{contact}`, which moves an \
                 object"
            ));
        }
        if s.waypoints.is_empty() {
            return Err(format!("segment {k} has no waypoints"));
        }
    }
    if first.start() != from {
        return Err(format!(
            "the motion starts {:e} away from `from`, at {:?}",
            first.start().max_delta(from),
            first.start()
        ));
    }
    if let Some(k) = (1..p.segments.len())
        .find(|&k| p.segments[k - 1].waypoints.last() != p.segments[k].waypoints.first())
    {
        let (a, b) = (p.segments[k - 1].end(), p.segments[k].start());
        return Err(format!(
            "segment {k} starts {:e} away from where segment {} ended ({a:?} ≠ {b:?})",
            a.max_delta(b),
            k - 1
        ));
    }
    if let Some((k, w)) = p.segments.iter().enumerate().find_map(|(k, s)| {
        s.waypoints
            .iter()
            .find(|w| !finite_config(w))
            .map(|w| (k, w))
    }) {
        return Err(format!(
            "segment {k} has a waypoint that is not finite: {w:?}"
        ));
    }
    validate_motion(problem, &p.segments, opts)
        .map_err(|v| format!("the validator rejects the motion (collisions aside): {v}"))?;
    let end = p.segments.last().map_or(from, |s| s.end());
    if p.reached && !end.approx_eq(towards, 0.0) {
        return Err(format!(
            "reports the target reached, but the motion ends {:e} away from it, at {end:?}",
            end.max_delta(towards)
        ));
    }
    Ok(())
}
