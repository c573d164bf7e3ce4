"""Every panel's response is a frozen dataclass with units in its field names (read by key too)."""

import dataclasses

import pytest

from ledlib.ui.case_panels import CaseResponse
from ledlib.ui.control_panels import ControlResponse, control_response
from ledlib.ui.sizing_panels import SizingResponse, sizing_response


@pytest.mark.parametrize("response_type", [CaseResponse, ControlResponse, SizingResponse])
def test_responses_are_frozen_dataclasses(response_type):
    assert dataclasses.is_dataclass(response_type) and response_type.__dataclass_params__.frozen


def test_control_and_sizing_responses_are_typed_and_read_by_key():
    control = control_response("1", "pd-gravity", 1.0, 20.0, 0.0)
    assert isinstance(control, ControlResponse) and control["stats"] is control.stats
    with pytest.raises(dataclasses.FrozenInstanceError):
        control.error = "changed"
    sizing = sizing_response("aluminium_6061", 0.40, 0.35)
    assert isinstance(sizing, SizingResponse) and sizing["table"] is sizing.table
    failed = sizing_response("steel", 0.20, 0.20)
    assert failed.result is None and "too far" in failed.error
