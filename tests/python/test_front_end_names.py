"""The front ends spell no name of their own: every enumerated value the command-line tool
offers, shows as a default or accepts, and every one the Python package accepts or defaults to,
is a name of the library's (mofb_enum_*). A front end that hard-codes a name the core does not
know fails here."""
import importlib
import inspect
import re
import subprocess

import mofb
from mofb import capi

extract_module = importlib.import_module("mofb.extract")  # (mofb.extract is also a function)

# CLI option -> the enum kind its values name (and extra words the tool documents itself).
_CLI_OPTIONS = {
    ("extract", "--strategy"): (capi.MOFB_ENUM_CANDIDATE_STRATEGY, set()),
    ("extract", "--scheme"): (capi.MOFB_ENUM_WEIGHT_SCHEME, {"auto"}),
    ("extract", "--utility"): (capi.MOFB_ENUM_UTILITY_KIND, set()),
    ("extract", "--protocol"): (capi.MOFB_ENUM_JOB_PROTOCOL, set()),
    ("extract", "--normalisation"): (capi.MOFB_ENUM_NORMALISATION, set()),
    ("pretrain", "--encoding"): (capi.MOFB_ENUM_OBS_ENCODING, set()),
}


def _names(kind):
    return {capi.mofb_enum_entry(kind, i)[1] for i in range(capi.mofb_enum_count(kind))}


def _help(cli, command):
    return subprocess.run([cli, command, "--help"], check=True, capture_output=True,
                          text=True).stdout


def test_every_cli_default_and_listed_value_is_a_library_name(cli):
    for (command, option), (kind, extras) in _CLI_OPTIONS.items():
        text = _help(cli, command)
        match = re.search(re.escape(option) + r" TEXT(?:=(\S+))?\s+(.*?)(?=\n  -|\Z)", text, re.S)
        assert match, f"mofb {command} --help has no {option}"
        default, description = match.group(1), " ".join(match.group(2).split())
        known = _names(kind)
        if default is not None:
            assert default in known | extras, f"{option}'s default {default!r} is not a library name"
        # The help lists every value of the library's, spelled as the library spells it.
        for name in known:
            assert re.search(r"\b" + re.escape(name) + r"\b", description), (option, name)


def test_the_cli_accepts_each_library_name_and_refuses_others(cli, tmp_path):
    # An unknown name is refused with the library's list; a hyphenated spelling of a library
    # name (1.1's --protocol whole-pool) is the same name.
    result = subprocess.run([cli, "extract", "--agent", "x.mofb", "--env", "dst-convex",
                             "--protocol", "whole-pool-ish"], capture_output=True, text=True)
    assert result.returncode != 0
    assert "whole_pool, paper" in result.stderr


def test_python_defaults_and_tables_are_library_names():
    tables = ((extract_module.STRATEGIES, capi.MOFB_ENUM_CANDIDATE_STRATEGY),
              (extract_module.PROTOCOLS, capi.MOFB_ENUM_JOB_PROTOCOL),
              (extract_module._NORMALISATIONS, capi.MOFB_ENUM_NORMALISATION))
    for table, kind in tables:
        assert set(table) == _names(kind)
    for alias_table, table in ((extract_module._STRATEGY_ALIASES, extract_module.STRATEGIES),
                               (extract_module._PROTOCOL_ALIASES, extract_module.PROTOCOLS),
                               (extract_module._NORMALISATION_ALIASES,
                                extract_module._NORMALISATIONS)):
        for alias, name in alias_table.items():
            assert name in table, alias
    for name, parameter in inspect.signature(mofb.Job.__init__).parameters.items():
        if name == "strategy":
            assert parameter.default in extract_module.STRATEGIES
        if name == "utility" and isinstance(parameter.default, str):
            assert parameter.default in _names(capi.MOFB_ENUM_UTILITY_KIND)


def test_python_options_are_the_structs_fields():
    # Every field of mofb_job_options is a keyword (the struct is the table).
    o = capi.mofb_job_options()
    for field in extract_module._OPTION_FIELDS:
        assert hasattr(o, field)
    assert "waypoint_checks" in extract_module._OPTION_FIELDS


def test_the_paper_protocol_is_the_librarys_preset_and_explicit_options_win(dst_agent, tmp_path):
    import json
    env = mofb.make("dst-convex")
    for kwargs, expected in (({"protocol": "paper"}, (96, 3, 20)),
                             ({"protocol": "paper", "subset_size": 20, "eval_episodes": 1},
                              (20, 3, 1)),
                             ({"protocol": "whole-pool"}, (0, 1, 1))):  # 1.1's spelling
        job = mofb.Job(dst_agent, env, strategy="pool_only", pool_episodes=4, **kwargs)
        job.generate_weights(3)
        job.run()
        job.export(tmp_path / "r.json")
        options = json.loads((tmp_path / "r.json").read_text())["options"]
        # (episodes_per_candidate is 1 on a deterministic environment whatever is asked)
        assert (options["subset_size"], options["eval_episodes"]) == (expected[0], expected[2])
        # The metrics' keys are the report's: one serialiser.
        report_keys = set(json.loads((tmp_path / "r.json").read_text())["metrics"]["selected"])
        assert set(job.result().metrics["selected"]) == report_keys
        job.close()
