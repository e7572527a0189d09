"""Shared fixtures of the g4motion Python tests: the paper's examples and seeded random poses."""

import json
import os
import pathlib

import numpy as np
import pytest

import g4motion

SOURCE_DIR = pathlib.Path(os.environ.get("G4MOTION_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXAMPLES = SOURCE_DIR / "papers" / "mullineux2018" / "examples.json"

# The keys of a solve spec (io/spec.hpp) that the examples' entries carry.
SPEC_KEYS = ("motion", "degree", "reference_point", "angle_unit", "poses", "body")


@pytest.fixture(scope="session")
def examples():
    with open(EXAMPLES, encoding="utf-8") as f:
        return json.load(f)["examples"]


@pytest.fixture
def example1_spec(examples):
    """The paper's example 1 (Section 6) as a solve spec: only the keys a spec has."""
    return {k: v for k, v in examples["example1"].items() if k in SPEC_KEYS}


def rotation_matrix(axis, angle):
    """Rodrigues' formula, right-handed: independent of the library."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


def random_pose(rng, scale=3.0):
    """A random unit pose (r, a, γ) with its independent rotation matrix and translation."""
    r = rng.uniform(-scale, scale, 3)
    a = rng.normal(size=3)
    a /= np.linalg.norm(a)
    gamma = rng.uniform(0.1, 2 * np.pi - 0.1)
    return g4motion.Pose.from_position_axis_angle(r, a, gamma), rotation_matrix(a, gamma), r


@pytest.fixture
def rng():
    return np.random.default_rng(20180403)
