"""Tianshou: a Collector over the env (AEC through parallel_to_aec) with role-level action masks honoured."""

import numpy as np
import pytest

pytest.importorskip("tianshou")

from tests.integrations.conftest import run_example  # noqa: E402

pytestmark = pytest.mark.integrations


def test_collector_honours_role_masks():
    ns = run_example("tianshou")
    stats, buffer = ns["stats"], ns["buffer"]
    assert stats.n_collected_steps == 100
    batch, _ = buffer.sample(0)                                 # every stored transition
    mask = np.asarray(batch.obs.mask, dtype=bool)
    assert mask.shape == (len(batch), 8)
    assert not mask.all(), "no role was ever masked: the test would not show that masks are honoured"
    assert mask[np.arange(len(batch)), batch.act].all(), "an action outside obs['action_mask'] was drawn"
