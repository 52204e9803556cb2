"""The service's settings (service/api/settings.py) read from the environment."""

from __future__ import annotations

import pytest

from service.api.settings import Settings


def test_settings_from_env() -> None:
    s = Settings.from_env(
        {
            "AFFIRL_PORT": "9000",
            "AFFIRL_DEFAULT_LEVELS": "qualitative, symbolic",
            "AFFIRL_API_KEY": "k",
            "AFFIRL_MODELS": "~/m",
        },
        port=None,
    )
    assert s.port == 9000 and s.default_levels == ("symbolic", "qualitative")
    assert s.writes_enabled and not str(s.models).startswith("~")
    assert Settings.from_env({"AFFIRL_DEFAULT_LEVELS": "none"}).default_levels == ()
    assert Settings.from_env({}, port=1234).port == 1234
    with pytest.raises(ValueError, match="AFFIRL_PORT"):
        Settings.from_env({"AFFIRL_PORT": "eighty"})
    with pytest.raises(ValueError, match="AFFIRL_DEFAULT_LEVELS"):
        Settings.from_env({"AFFIRL_DEFAULT_LEVELS": "symbolic,vibes"})
    assert Settings.from_env(Settings(api_key="k", port=1).to_env()).port == 1
