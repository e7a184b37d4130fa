"""Shared test settings: hypothesis profiles sized for a 2-core CI machine.

``make test`` and CI use the derandomized profile "ci": the examples follow
from each test's source, so every clone and every run draws the same ones
(hypothesis keeps no example database between fresh clones).  That is loaded
here by default, so CI needs no environment variable.  To explore other
draws, as every property must hold for any seed, choose the random profile:

    pytest --hypothesis-profile=dev --hypothesis-seed=N tests/...
"""

from hypothesis import HealthCheck, settings

settings.register_profile(
    "dev", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("ci", settings.get_profile("dev"), derandomize=True, database=None)
settings.load_profile("ci")  # --hypothesis-profile on the command line overrides this
