"""mps.Options over the option table: attribute and item access, the dict round trip, the
table's ranges and its errors (the same fields and messages as scene files and --set)."""

import copy

import pytest

import mps


def test_defaults_match_the_table_and_attributes_match_items():
    options = mps.Options()
    for key in mps.Options.keys():
        assert options[key] == mps.Options.describe(key)["default"], key
    assert options.beta == options["beta"] == 0.97
    assert options.solver.tolerance == options["solver.tolerance"]
    assert options.scheme.source == "mixed"
    assert options.time_step.dt_max == options["time_step.dt_max"]


def test_attribute_and_item_writes_go_through_the_table():
    options = mps.Options()
    options.solver.tolerance = 1e-6
    options["time_step.cfl"] = 0.3
    options.scheme.surface = "neighbor_count"
    options.solver.warm_start = False
    options.threads = 1
    assert options["solver.tolerance"] == 1e-6
    assert options.time_step.cfl == 0.3
    assert options["scheme.surface"] == "neighbor_count"
    assert options.solver.warm_start is False
    assert options.threads == 1


def test_dict_round_trip_is_exact():
    options = mps.Options(scheme="koshizuka_oka_1996")
    options.solver.tolerance = 1.234567890123e-7
    options.re_laplacian = 2.4
    values = options.to_dict()
    assert list(values) == mps.Options.keys()
    again = mps.Options(values)
    assert again == options
    assert again.to_dict() == values
    assert again.scheme.source == "number_density"


def test_copies_are_independent():
    options = mps.Options()
    other = copy.deepcopy(options)
    other.beta = 0.9
    assert options.beta == 0.97
    assert options.copy() == options


def test_out_of_range_value_names_the_field_and_value():
    options = mps.Options()
    with pytest.raises(mps.InputError) as error:
        options.solver.tolerance = -1.0
    assert isinstance(error.value, ValueError)
    assert error.value.field == "options.solver.tolerance"
    assert float(error.value.value) == -1.0
    assert options.solver.tolerance == mps.Options().solver.tolerance  # unchanged


def test_bad_choice_and_bad_type_name_the_field():
    options = mps.Options()
    with pytest.raises(mps.InputError) as error:
        options.scheme.source = "magic"
    assert error.value.field == "options.scheme.source"
    assert error.value.value == "magic"
    with pytest.raises(mps.InputError) as error:
        options["beta"] = [1, 2]
    assert error.value.field == "options.beta"


def test_unknown_names_raise_the_python_errors():
    options = mps.Options()
    with pytest.raises(AttributeError):
        options.no_such_option
    with pytest.raises(AttributeError):
        options.solver.no_such_option = 1
    with pytest.raises(KeyError):
        options["solver.nothing"]
    with pytest.raises(mps.InputError) as error:
        mps.Options({"solver.nothing": 1})
    assert error.value.field == "options.solver.nothing"
    assert not hasattr(options, "nothing")
    assert "tolerance" in dir(options.solver)


def test_describe_gives_the_declaration():
    entry = mps.Options.describe("time_step.cfl")
    assert entry["type"] == "real"
    assert entry["flag"] == "--cfl"
    assert entry["changes_results"] is True
    assert "mixed" in mps.Options.describe("scheme.source")["choices"]
    assert mps.Options.describe("threads")["changes_results"] is False
    assert set(mps.Options.scheme_presets()) == {"default", "koshizuka_oka_1996"}


def test_numpy_numbers_are_values_too():
    import numpy
    options = mps.Options()
    options.solver.tolerance = numpy.float64(1e-7)
    options.threads = numpy.int32(3)
    assert options.solver.tolerance == 1e-7 and options.threads == 3
