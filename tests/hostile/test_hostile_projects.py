"""Every leaf of every example replaced by a hostile value: a clear ProjectError at that leaf, or a
document that evaluates, samples and builds frames over its whole range without raising."""

import random

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from tests.hostile.mutations import (HOSTILE, dotted, example_projects, leaf_classes, mutated_text, names_the_leaf,
                                     outcome, random_mutation)

PROJECTS = example_projects()
CASES = [(name, path) for name, raw in PROJECTS.items() for path in leaf_classes(raw).values()]


@pytest.mark.parametrize("name, path", CASES, ids=[f"{n}:{dotted(p)}" for n, p in CASES])
def test_a_hostile_leaf_is_an_error_at_that_leaf_or_harmless(name, path):
    raw = PROJECTS[name]
    for label, value in HOSTILE.items():
        result = outcome(mutated_text(raw, path, value))
        if result.kind == "error":
            assert names_the_leaf(result.problems, path), (label, result.problems)


@settings(max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(sorted(PROJECTS)), st.integers(0, 2**32 - 1))
def test_random_mutations_of_the_examples_never_crash(name, seed):
    label, text = random_mutation(PROJECTS[name], random.Random(seed))
    outcome(text)  # raises on anything but a ProjectError or a working document
