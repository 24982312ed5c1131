"""A participant's drawing habits (the per-person part of the behaviour model), per noise model."""
from __future__ import annotations

import dataclasses
import zlib
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Style:
    """Habits of one designer; every magnitude relative to inkWidth unless stated.

    Stylus pressure and tilt are drawn per participant and are the same for Shape and
    Scribble strokes (the paper found neither feature significant: p = 0.34 and 0.70).
    """

    width_frac: float  # Shape inkWidth as a fraction of the sketch scale
    scribble_width_ratio: float  # Scribble inkWidth / Shape inkWidth
    brush: int  # 0 ribbon, 1 sweep
    lateral_dev: float  # low-frequency deviation, × inkWidth (0.2..0.6)
    jitter: float  # high-frequency jitter, × inkWidth (0.05..0.1)
    end_error: float  # max shortfall/overshoot at junctions, × inkWidth (<= 1.5)
    hook_prob: float
    split_prob: float  # an edge drawn as two strokes continuing each other
    long_stroke_prob: float  # one stroke over 2-3 connected edges
    two_canvas_prob: float  # a shared edge drawn partly on each face's canvas
    scribble_share: float  # share of faces scribbled (0.7..1)
    scribble_fill: tuple[float, float]  # fraction of a face a Scribble covers
    scribble_pitch: float  # zig-zag pitch as a fraction of the face size (sqrt of its area)
    shape_speed: float  # mean pen speed on Shape strokes, × scale per second
    scribble_speed_ratio: float  # Scribble speed / Shape speed
    sample_hz: float  # tablet sampling rate (60..240)
    pressure_mean: float
    pressure_sd: float
    tilt_mean: tuple[float, float]  # radians
    tilt_sd: float
    twist_mean: float  # radians
    interleave: float  # probability that a Scribble is drawn among the Shape strokes
    colour_shape: tuple[float, float, float]
    colour_scribble: tuple[float, float, float]
    colour_noise: tuple[float, float, float]
    face_tones: float  # 0, or the spread of a per-face tone added to the Scribble colour
    closed_stroke_prob: float  # a small closed edge cycle (face/opening boundary, ring) drawn in one stroke
    # habits of the "real" noise model only (their defaults leave the "paper" model as it is)
    wobble: float = 0.0  # low-frequency deviation, × the stroke's length (median over strokes)
    wobble_spread: float = 0.0  # standard deviation of its logarithm from stroke to stroke
    end_error_length: float = 0.0  # mean further shortfall/overshoot at each end, × the stroke's length
    hook_length: tuple[float, float] = (0.3, 1.5)  # end hook length, × inkWidth
    hook_angle: tuple[float, float] = (np.pi / 4, 5 * np.pi / 6)  # end hook turn, radians (pi: straight back)
    sample_spread: float = 0.0  # standard deviation of the log of a Shape stroke's sampling rate / sample_hz


#: Noise models: "paper" is the behaviour model the simulated dataset was built with (imprecision
#: in units of inkWidth, as MR.Sketch strokes look in the paper's figures); "real" adds what
#: people drawing real 3D sketches do (see :data:`REAL_RANGES`).
NOISE_MODELS = ("paper", "real")

#: The "real" model's per-participant ranges, drawn (in this order) after every "paper" habit.
#: Fitted once, by hand, against real VR strokes (the CASSIE tuning sketches: each stroke's
#: input samples against CASSIE's own neatened curve of it) measured with the same per-stroke
#: statistics as the simulated strokes against their ground-truth edge: deviation from the
#: intended curve relative to length (median and 90th percentile), largest deviation, end gaps,
#: end hooks, split and over-sketched curves, length, sample spacing. Each range (and the
#: constants below and in ``shape_path``) was shifted by hand until the simulated median and 90th
#: percentile of each statistic came within a factor 1.25 of the real ones over the 47 sketches
#: (seed 0), except the over-sketching ones, which the paper's exact stroke counts fix (CASSIE's
#: structured sketches draw each curve about once), and the longest strokes' length, slightly
#: above; the table is the result, not a runtime fit.
REAL_RANGES: dict[str, tuple[float, float]] = {
    "wobble": (0.065, 0.125),
    "wobble_spread": (0.4, 0.7),
    "end_error_length": (0.016, 0.03),
    "hook_prob": (0.45, 0.7),
    "hook_length_max": (5.0, 9.0),
    # real structured sketches hardly split a curve over two strokes
    "split_prob": (0.0, 0.04),
    "sample_spread": (0.5, 0.7),
}
#: The "real" model's controller sampling rates (one per participant; each Shape stroke's varies
#: about it, ``sample_spread``, as a recording thinned by distance would): VR strokes are
#: recorded with about ten samples each, far sparser than a tablet's 60-240 Hz.
REAL_SAMPLE_HZ = (15.0, 22.0, 30.0)
#: The "real" model's end hooks turn more sharply than the "paper" ones, but seldom straight back.
REAL_HOOK_ANGLE = (np.pi / 2, 7 * np.pi / 8)


def participant_style(participant: str, *, seed: int = 0, noise_model: str = "paper") -> Style:
    """Draw the habits of *participant* (deterministic in participant, seed and noise model).

    Parameters
    ----------
    participant : str
        ``P01`` … ``P10``, ``E01``, ``E02`` (any string works).
    seed : int
        Dataset seed.
    noise_model : {"paper", "real"}
        "real" draws the habits of :data:`REAL_RANGES` after the "paper" ones (so every other
        habit keeps its value) and uses them in place of the "paper" hooks, splits and
        sampling rate.
    """
    if noise_model not in NOISE_MODELS:
        raise ValueError(f"expected a noise model in {NOISE_MODELS}, got {noise_model!r}")
    rng = np.random.default_rng([seed, zlib.crc32(participant.encode())])
    palette = rng.uniform(0.0, 1.0, size=(3, 3))
    distinct_colours = rng.uniform() < 0.7  # some use a distinct colour for Scribbles, some one colour
    shape_colour = tuple(float(c) for c in palette[0])
    scribble_colour = tuple(float(c) for c in (palette[1] if distinct_colours else palette[0]))
    style = Style(
        width_frac=float(rng.uniform(0.0015, 0.004)),
        scribble_width_ratio=float(rng.uniform(1.0, 1.6)),
        brush=int(rng.uniform() < 0.5),
        lateral_dev=float(rng.uniform(0.2, 0.6)),
        jitter=float(rng.uniform(0.05, 0.1)),
        end_error=float(rng.uniform(0.6, 1.5)),
        hook_prob=float(rng.uniform(0.08, 0.22)),
        split_prob=float(rng.uniform(0.15, 0.35)),
        long_stroke_prob=float(rng.uniform(0.05, 0.15)),
        two_canvas_prob=float(rng.uniform(0.1, 0.3)),
        scribble_share=float(rng.uniform(0.7, 1.0)),
        scribble_fill=(float(rng.uniform(0.4, 0.6)), float(rng.uniform(0.7, 0.9))),
        scribble_pitch=float(rng.uniform(0.04, 0.12)),
        shape_speed=float(rng.uniform(0.4, 1.0)),
        scribble_speed_ratio=float(rng.uniform(1.6, 3.0)),
        sample_hz=float(rng.choice([60.0, 120.0, 240.0])),
        # people differ far more stroke to stroke than from each other (the paper: p = 0.34)
        pressure_mean=float(rng.uniform(0.54, 0.56)),
        pressure_sd=float(rng.uniform(0.15, 0.2)),
        tilt_mean=(float(rng.uniform(-0.3, 0.3)), float(rng.uniform(-0.3, 0.3))),
        tilt_sd=float(rng.uniform(0.15, 0.25)),
        twist_mean=float(rng.uniform(-np.pi, np.pi)),
        interleave=float(rng.uniform(0.0, 0.25)),
        colour_shape=shape_colour,
        colour_scribble=scribble_colour,
        colour_noise=tuple(float(c) for c in palette[2]),
        # many shade each face in its own tone, which sets Scribbles apart from their neighbours
        face_tones=float(rng.uniform(0.15, 0.3)) if rng.uniform() < 0.6 else 0.0,
        # drawn last so that every other habit keeps its value. Designers often outline a
        # small closed shape -- a window, an opening, a small polygonal face, a circle or the
        # ring of a dome -- in one continuous movement ending where it began (a circle is
        # hardly ever drawn as arcs between its junctions). That is a habit of some people
        # more than of others, and most boundaries are still drawn edge by edge (corners are
        # natural places to lift the pen, and long strokes over 2-3 edges are rarer still,
        # 5-15 %): so a minority of the eligible cycles, 10-35 % of them per person -- above
        # the long-stroke habit, as a small closed shape is the easiest one to draw in one go
        closed_stroke_prob=float(rng.uniform(0.1, 0.35)),
    )
    if noise_model == "paper":
        return style
    real = {name: float(rng.uniform(lo, hi)) for name, (lo, hi) in REAL_RANGES.items()}
    return dataclasses.replace(
        style, wobble=real["wobble"], wobble_spread=real["wobble_spread"], end_error_length=real["end_error_length"],
        hook_prob=real["hook_prob"], hook_length=(3.0, real["hook_length_max"]), hook_angle=REAL_HOOK_ANGLE,
        split_prob=real["split_prob"],
        sample_spread=real["sample_spread"], sample_hz=float(rng.choice(REAL_SAMPLE_HZ)))
