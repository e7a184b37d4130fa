"""Shared test settings: hypothesis profiles sized for a 2-core CI machine, and a fixture that
stops Double DQN training as Ctrl-C does.

``make test`` and CI use the derandomized profile "ci": the examples follow
from each test's source, so every clone and every run draws the same ones
(hypothesis keeps no example database between fresh clones).  That is loaded
here by default, so CI needs no environment variable.  To explore other
draws, as every property must hold for any seed, choose the random profile:

    pytest --hypothesis-profile=dev --hypothesis-seed=N tests/...
"""

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "dev", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("ci", settings.get_profile("dev"), derandomize=True, database=None)
settings.load_profile("ci")  # --hypothesis-profile on the command line overrides this


@pytest.fixture
def stop_training_after(monkeypatch):
    """``stop(n)``: the next ``train()`` stops after ``n`` episodes (KeyboardInterrupt in the
    n + 1-th, as Ctrl-C stops it), so its schedules stay those of the full run."""
    import elastolab.designs.dqn.training as training

    original = training.n_step_transitions  # called once an episode

    def stop(episodes: int) -> None:
        rounds = {"n": 0}

        def counted(*args):
            rounds["n"] += 1
            if rounds["n"] > episodes:
                raise KeyboardInterrupt
            return original(*args)

        monkeypatch.setattr(training, "n_step_transitions", counted)

    return stop
