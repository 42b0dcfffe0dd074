"""Shared test settings: hypothesis profiles and the package's config directory."""

import os
import pathlib

from hypothesis import HealthCheck, Phase, settings

CONFIG = pathlib.Path(__file__).resolve().parents[1] / 'config'

settings.register_profile(
    'default', deadline=None, max_examples=60,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile(
    'thorough', deadline=None, max_examples=1000,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile(
    'debug', deadline=None, max_examples=300, phases=[Phase.explicit, Phase.reuse, Phase.generate])
settings.load_profile(os.environ.get('HYPOTHESIS_PROFILE', 'default'))
