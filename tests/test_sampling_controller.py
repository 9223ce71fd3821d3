"""Time-critical controller on a fake clock and a cost model (deterministic, no rendering)."""

from __future__ import annotations

import pytest

from fcvr_vtk.sampling import ControllerLimits, Decision, FrameLoop, TimeCriticalController


class FakeClock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


class CostModel:
    """Seconds of a frame: a fixed part plus a part per sample (rate x pixels)."""

    def __init__(self, fixed: float, per_rate: float, power: float = 1.0) -> None:
        self.fixed, self.per_rate, self.power = fixed, per_rate, power

    def __call__(self, d: Decision) -> float:
        return self.fixed + self.per_rate * d.rate**self.power * d.resolution**2


CONTROLLER_COST = 0.002  # the fake clock also advances while the controller decides


def run(loop: FrameLoop, clock: FakeClock, cost: CostModel, frames: int) -> list[tuple]:
    """(seconds, decision) per frame; the controller's own cost falls inside the frame."""
    out = []
    for _ in range(frames):
        d = loop.begin()
        clock.now += CONTROLLER_COST + cost(d)
        out.append((loop.end(), d))
    return out


def make(limits: ControllerLimits):
    clock = FakeClock()
    return FrameLoop(TimeCriticalController(limits), clock), clock


def within(seconds: float, fps: float, tol: float = 0.10) -> bool:
    return abs(1.0 / seconds - fps) <= tol * fps


def test_converges_then_recovers_after_a_load_step() -> None:
    limits = ControllerLimits(target_fps=10.0, min_rate=0.05, max_rate=4.0)
    loop, clock = make(limits)
    cost = CostModel(fixed=0.02, per_rate=0.4)  # max rate: 1.6 s a frame
    frames = run(loop, clock, cost, 15)
    first_ok = next(i for i, (s, _) in enumerate(frames) if within(s, 10.0))
    assert first_ok <= 10
    assert all(within(s, 10.0) for s, _ in frames[first_ok:])
    # the expected rate holds the target: fixed + per_rate * rate = 0.1 s (with the controller)
    assert frames[-1][1].rate == pytest.approx((0.1 - 0.02 - CONTROLLER_COST) / 0.4, rel=0.12)
    cost.per_rate *= 3.0  # a heavier view: the same rate now takes three times as long
    after = run(loop, clock, cost, 15)
    assert not within(after[0][0], 10.0)
    recovered = next(i for i, (s, _) in enumerate(after) if within(s, 10.0))
    assert recovered <= 10 and all(within(s, 10.0) for s, _ in after[recovered:])
    assert all(d.resolution == 1.0 for _, d in frames + after)  # the rate sufficed


def test_stays_in_bounds_and_lowers_resolution_only_at_the_minimum_rate() -> None:
    limits = ControllerLimits(target_fps=10.0, min_rate=0.25, max_rate=2.0, min_resolution=0.25)
    loop, clock = make(limits)
    assert loop.controller.levels == pytest.approx((1.0, 0.5**0.5, 0.5, 0.5**1.5, 0.25))
    cost = CostModel(fixed=0.01, per_rate=1.2)  # even the minimum rate takes 0.31 s
    frames = run(loop, clock, cost, 30)
    decisions = [d for _, d in frames]
    for d in decisions:
        assert limits.min_rate <= d.rate <= limits.max_rate
        assert d.resolution in loop.controller.levels
    for before, after in zip(decisions, decisions[1:], strict=False):
        if after.resolution < before.resolution:  # a coarser level only from the minimum rate
            assert before.rate == limits.min_rate
    assert decisions[-1].resolution < 0.75 and within(frames[-1][0], 10.0)
    # time to spare: the resolution comes back to full, a level at a time, and then the rate rises
    cost.per_rate = 0.05
    later = [d for _, d in run(loop, clock, cost, 30)]
    resolutions = [d.resolution for d in later]
    assert resolutions == sorted(resolutions) and resolutions[-1] == 1.0
    assert later[-1].rate > 2 * limits.min_rate
    # a load no setting can meet: pinned at the lower bounds, never beyond
    cost.per_rate, cost.fixed = 100.0, 5.0
    worst = run(loop, clock, cost, 30)
    assert worst[-1][1] == Decision(limits.min_rate, limits.min_resolution)
    # a load far below the target: pinned at the highest rate and full resolution
    cost.per_rate, cost.fixed = 0.001, 0.0
    best = run(loop, clock, cost, 30)
    assert best[-1][1] == Decision(limits.max_rate, 1.0)


def test_damping_settles_a_cost_steeper_than_eq_4_1_assumes() -> None:
    # Frame time growing with the square of the rate: undamped Eq 4.1 jumps between two rates
    # for ever (S_n = const / S_{n-1}); the damped controller settles on the target.
    cost = CostModel(fixed=0.0, per_rate=0.1, power=2.0)
    for gain, settles in ((1.0, False), (0.7, True)):
        loop, clock = make(ControllerLimits(target_fps=10.0, min_rate=0.01, max_rate=4.0, gain=gain))
        frames = run(loop, clock, cost, 25)
        assert all(within(s, 10.0) for s, _ in frames[-10:]) == settles


def test_bad_measurements_change_nothing_and_bad_limits_are_refused() -> None:
    ctrl = TimeCriticalController(ControllerLimits())
    before = ctrl.decision
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        assert ctrl.update(bad) == before
    with pytest.raises(ValueError, match="min_rate"):
        ControllerLimits(min_rate=2.0, max_rate=1.0)
    with pytest.raises(ValueError, match="gain"):
        ControllerLimits(gain=0.0)


def test_scene_sections_validate_and_round_trip() -> None:
    from fcvr_vtk.errors import SceneError
    from fcvr_vtk.scene import Scene

    scene = Scene()
    assert scene.time_critical.interactive and not scene.time_critical.still
    assert scene.time_critical.target_fps == 10.0 and not scene.adaptive.enabled
    scene.time_critical.target_fps = 15
    scene.adaptive.dilation = 7
    assert Scene.from_json(scene.to_json()) == scene
    old = scene.to_dict()
    del old["time_critical"], old["adaptive"]  # a file written before these sections
    assert Scene.from_dict(old).adaptive.dilation == 5
    for section, field, value, message in (
        ("adaptive", "dilation", 4, "adaptive.dilation must be 0 or an odd filter size"),
        ("adaptive", "ratio", 1.5, "adaptive.ratio must be >= 2"),
        ("adaptive", "threshold", 0.0, "adaptive.threshold must be > 0"),
        ("adaptive", "correction", "after", "adaptive.correction must be one of"),
        ("time_critical", "target_fps", 0.0, "time_critical.target_fps must be >= 0.1"),
        ("time_critical", "min_resolution", 0.0, "time_critical.min_resolution must be >= 0.1"),
    ):
        with pytest.raises(SceneError, match=message):
            setattr(getattr(scene, section), field, value)
