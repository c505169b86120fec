"""Shared test settings: hypothesis profiles.

* ``ci`` (default): few examples, no deadline; the whole suite runs in minutes.
* ``thorough``: many examples, for long runs:  VEP_HYPOTHESIS_PROFILE=thorough python -m pytest
"""

import os

from hypothesis import HealthCheck, settings

settings.register_profile("ci", max_examples=25, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("thorough", max_examples=600, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("VEP_HYPOTHESIS_PROFILE", "ci"))
