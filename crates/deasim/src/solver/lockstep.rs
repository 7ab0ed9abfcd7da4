//! Lockstep lanes: several independent integrations advanced together on one thread.
//!
//! An adaptive run is a chain of dependent evaluations: stage i + 1 of a step needs
//! kᵢ = f(t + cᵢh, yᵢ), and each f waits on its own arithmetic (for the DEA models a
//! table lookup and a polynomial, or a ln and exps), so one run leaves most of a core
//! idle. A driver written as a resumable *lane* ([`Lockstep`]: choose a trial step,
//! take it, accept or reject it) can take the trial steps of K lanes stage by stage
//! across them: K independent chains, which the processor overlaps. Each lane's
//! arithmetic is exactly that of the run alone, so its bits are too; only the order in
//! which runs finish changes. [`run_lanes`] keeps [`LANES`] lanes going, and a lane
//! whose run ends takes the next problem at once.

/// A resumable integration that can step in lockstep with others of its kind.
pub(super) trait Lockstep: Sized {
    /// Chooses the next trial step; `false` when the run has ended instead.
    fn prepare(&mut self) -> bool;

    /// The trial steps of K prepared lanes at once (stage by stage across them), each
    /// then accepted or rejected and the next one prepared: `false` for each lane
    /// whose run ended. Each lane's arithmetic is that of the lane alone (K = 1).
    fn step_lanes<const K: usize>(lanes: [&mut Self; K]) -> [bool; K];
}

/// How many runs [`run_lanes`] keeps going on one thread (its step code has arms for
/// up to four).
pub(super) const LANES: usize = 4;
// Four chains fill the pipeline: on the studies of the README, two DOP853 lanes run
// 1.3× and four 1.45× faster than one; eight are no faster than four.

/// Runs the lanes that `next` hands out (each not yet prepared), [`LANES`] at a time
/// on this thread, and gives each to `done` with its tag once its run has ended.
pub(super) fn run_lanes<L: Lockstep, T>(
    mut next: impl FnMut() -> Option<(T, L)>,
    mut done: impl FnMut(T, L),
) {
    let mut slots: [Option<(T, L)>; LANES] = std::array::from_fn(|_| None);
    loop {
        for slot in slots.iter_mut() {
            while slot.is_none() {
                let Some((tag, mut lane)) = next() else {
                    break;
                };
                if lane.prepare() {
                    *slot = Some((tag, lane));
                } else {
                    done(tag, lane);
                }
            }
        }
        let mut live = [true; LANES];
        {
            let mut refs = slots.each_mut().map(|s| s.as_mut().map(|(_, lane)| lane));
            let mut index = [0usize; LANES];
            let mut count = 0;
            for (i, r) in refs.iter().enumerate() {
                if r.is_some() {
                    index[count] = i;
                    count += 1;
                }
            }
            macro_rules! take {
                ($($k:literal),*) => {
                    [$(refs[index[$k]].take().expect("an active lane")),*]
                };
            }
            // Fewer than LANES active: nothing is left to start (the tail).
            fn widen<const K: usize>(x: [bool; K]) -> [bool; LANES] {
                let mut out = [true; LANES];
                out[..K].copy_from_slice(&x);
                out
            }
            let stepped = match count {
                0 => return,
                1 => widen(L::step_lanes(take!(0))),
                2 => widen(L::step_lanes(take!(0, 1))),
                3 => widen(L::step_lanes(take!(0, 1, 2))),
                _ => widen(L::step_lanes(take!(0, 1, 2, 3))),
            };
            for k in 0..count {
                live[index[k]] = stepped[k];
            }
        }
        for (slot, live) in slots.iter_mut().zip(live) {
            if !live {
                if let Some((tag, lane)) = slot.take() {
                    done(tag, lane);
                }
            }
        }
    }
}
