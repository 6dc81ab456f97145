import numpy as np
import pytest

from landlab_mdslide.md import Parameters


@pytest.fixture
def uniform_params():
    """A uniform surface (no zone-to-zone randomness) whose wet friction is below tan(alpha).

    The preset's mean wet friction (0.6) exceeds tan(30 deg) = 0.577, so on its uniform
    surface nothing would ever move; 0.55 makes every block trigger within 100-200 steps.
    """
    return Parameters(friction_sd=0.0, cohesion_sd=0.0, mu_slow=0.55, mu_dlow=0.56)


@pytest.fixture(scope="session")  # immutable: hypothesis tests may take it too
def free_params():
    """Pair forces alone: flat, frictionless, cohesionless, inviscid, dry."""
    return Parameters(
        slope_deg=0.0,
        mu_s=0.0,
        mu_slow=0.0,
        mu_d=0.0,
        mu_dlow=0.0,
        friction_sd=0.0,
        cohesion_mean=0.0,
        cohesion_sd=0.0,
        viscosity=0.0,
        v_threshold=0.0,
        water_per_step=0.0,
        stiffness=10.0,
    )


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)


def pytest_report_header(config):
    """Print the fuzz harness's budget and seed at the top of every run (CI's log)."""
    from test_fuzz import MAX_EXAMPLES

    return (
        f"fuzz harness (tests/test_fuzz.py): hypothesis derandomize=True (fixed examples, "
        f"no database), max_examples={MAX_EXAMPLES}, numpy noise seeded from the drawn "
        f"examples, no deadline"
    )
