#!/usr/bin/python3
"""Proves the ABI gate fails when it should: builds deliberately broken copies of libmofb.so.1
in a temporary directory and requires check_abidiff.sh to reject each one, after checking that
an unmodified relink of the same objects passes.

The copies are relinked from the build's own object files, the core's without their DWARF
(their commands come from compile_commands.json); each recompiles at most one source against
patched headers:
  unmodified - nothing changed: must pass (else the method itself is unsound)
  private    - a member added to the private struct behind the mofb_job handle: must pass
  removed    - mofb_env_clone left out of the version script: an exported function removed
  retyped    - mofb_env_episode_steps(uint64_t *out) becomes (uint32_t *out)
  inserted   - a field inserted in the middle of mofb_env_options (a layout change behind a
               pointer, which abidiff reports with exit code 4, not 8)
  appended   - a field appended to mofb_env_options: compatible by the struct_size rules, but
               it must be declared in abidiff.suppr, so undeclared it fails, and declared
               (a [suppress_type] block, as a release would add) it passes

Usage: check_gate_catches_breaks.py BUILD_DIR SOURCE_DIR LIBRARY
(LIBRARY: the built libmofb.so.1.x.y, whose file name follows the project version)
"""
import json
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent


def library_objects(build: pathlib.Path):
    """(source, object path, compile command) of every object of the shared library."""
    entries = json.loads((build / "compile_commands.json").read_text())
    objects = []
    for e in entries:
        src = pathlib.Path(e["file"])
        args = shlex.split(e["command"])
        out = pathlib.Path(e["directory"]) / args[args.index("-o") + 1]
        # The objects of the library's two targets, by their directories: the C layer's
        # (mofb.dir, one object per source) and the core's (mofb_core.dir: its unity batches
        # under MOFB_UNITY_BUILD, the sources that stay out of them, the generated ones).
        if not any(f"/CMakeFiles/{target}.dir/" in str(out) for target in ("mofb", "mofb_core")):
            continue
        objects.append((src, out, e))
    return objects


def without_core_dwarf(objects, out_dir: pathlib.Path):
    """{object: the object each copy links}: the core's objects stripped of their DWARF, once.
    The gate reads the exported functions and the public types, all in the C layer's objects
    (the core knows nothing of the C ABI); the core's DWARF is most of the library's 136 MB,
    and relinking and reading it again for every copy was most of this test's time. The
    unmodified copy passing shows that the stripped DWARF held nothing the gate compares."""
    out_dir.mkdir(parents=True)
    linked = {}
    for i, (_, obj, _) in enumerate(objects):
        if "/CMakeFiles/mofb_core.dir/" in str(obj):
            linked[obj] = out_dir / f"{i}-{obj.name}"
            subprocess.run(["objcopy", "--strip-debug", str(obj), str(linked[obj])], check=True)
        else:
            linked[obj] = obj
    return linked


def needed_libraries(lib: pathlib.Path):
    dynamic = subprocess.run(["readelf", "-d", str(lib)], check=True, capture_output=True, text=True).stdout
    return [f"-l:{name}" for name in re.findall(r"\(NEEDED\)\s+Shared library: \[(.+?)\]", dynamic)
            if not name.startswith(("libc.so", "libm.so", "ld-linux", "libgcc_s", "libstdc++"))]


def link(objects, map_file, out_dir: pathlib.Path, libs, file_name):
    out_dir.mkdir(parents=True)
    target = out_dir / file_name
    subprocess.run(["c++", "-shared", "-g", f"-Wl,--version-script={map_file}", "-Wl,--no-undefined",
                    "-Wl,-soname,libmofb.so.1", "-fopenmp", "-o", str(target), *map(str, objects), *libs],
                   check=True)
    return target


def recompile(entry, source: pathlib.Path, include_dir: pathlib.Path, out: pathlib.Path):
    """The build's command for `entry`, on `source`, with `include_dir` searched first."""
    args = shlex.split(entry["command"])
    args[args.index("-o") + 1] = str(out)
    args[args.index("-c") + 1] = str(source)
    args = [a for a in args if a not in ("-MD",)]
    if "-MF" in args:
        i = args.index("-MF")
        del args[i:i + 2]
    if "-MT" in args:
        i = args.index("-MT")
        del args[i:i + 2]
    args.insert(1, f"-I{include_dir}")
    # The broken layouts would stop at capi/marshal.h's compile-time size checks, which catch
    # them first in a real build; this test is about what abidiff catches, so it skips them.
    args.insert(1, "-DMOFB_ABI_GATE_BROKEN_LAYOUT")
    subprocess.run(args, check=True, cwd=entry["directory"], stderr=subprocess.DEVNULL)


def patched(text: str, old: str, new: str, what: str) -> str:
    if old not in text:
        raise SystemExit(f"FAIL: cannot build the '{what}' break: {old!r} not found")
    return text.replace(old, new, 1)


def main(build: pathlib.Path, source: pathlib.Path, real: pathlib.Path) -> int:
    objects = library_objects(build)
    by_name = {o[0].name: o for o in objects}
    if len(objects) < 10 or "env_api.cpp" not in by_name or "extract_api.cpp" not in by_name:
        raise SystemExit("FAIL: the library's objects are not in compile_commands.json")
    libs = needed_libraries(real)
    map_text = (source / "src" / "libmofb.map").read_text()
    env_h = (source / "include" / "mofb" / "env.h").read_text()
    env_cpp = by_name["env_api.cpp"][0].read_text()
    job_handle_h = (source / "src" / "capi" / "job_handle.h").read_text()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(os.environ.get("MOFB_ABI_WORKDIR", tmp))
        linked = without_core_dwarf(objects, tmp / "core-objects")

        def variant(name, map_body=map_text, env_header=None, env_source=None, job_handle=None):
            """A relinked copy of the library: env_api.cpp rebuilt against a patched env.h
            (and optionally a patched env_api.cpp), extract_api.cpp against a patched private
            job_handle.h, or neither. Returns (library, root of the headers it ships)."""
            d = tmp / name
            d.mkdir(parents=True)
            overlay = d / "overlay"
            shutil.copytree(source / "include", overlay)
            shutil.copy(build / "include" / "mofb" / "version.h", overlay / "mofb" / "version.h")
            objs = dict(linked)
            if env_header is not None:
                (overlay / "mofb" / "env.h").write_text(env_header)
                src = d / "env_api.cpp"
                src.write_text(env_source if env_source is not None else env_cpp)
                recompile(by_name["env_api.cpp"][2], src, overlay, d / "env_api.o")
                objs[by_name["env_api.cpp"][1]] = d / "env_api.o"
            if job_handle is not None:
                (overlay / "capi").mkdir()
                (overlay / "capi" / "job_handle.h").write_text(job_handle)
                src = by_name["extract_api.cpp"][0]
                recompile(by_name["extract_api.cpp"][2], src, overlay, d / "extract_api.o")
                objs[by_name["extract_api.cpp"][1]] = d / "extract_api.o"
            (d / "libmofb.map").write_text(map_body)
            return link(list(objs.values()), d / "libmofb.map", d / "lib", libs, real.name), d

        def gate(built, suppressions=None):
            lib, root = built
            # A copy ships its own (possibly patched) public headers: abidiff reads those.
            headers_root = root / "shipped"
            (headers_root / "include").mkdir(parents=True, exist_ok=True)
            shutil.copytree(root / "overlay", headers_root / "include", dirs_exist_ok=True)
            shutil.rmtree(headers_root / "include" / "capi", ignore_errors=True)
            command = [str(HERE / "check_abidiff.sh"), str(lib), str(headers_root), str(build)]
            if suppressions is not None:
                (root / "declared.suppr").write_text((HERE / "abidiff.suppr").read_text() + suppressions)
                command += [str(HERE / "libmofb.so.1.abi"), str(root / "declared.suppr")]
            r = subprocess.run(command, capture_output=True, text=True)
            return r.returncode, r.stdout + r.stderr

        cases = [
            # (name, variant arguments, must the gate fail?, text the report must contain)
            ("unmodified", {}, False, ""),
            ("private", dict(job_handle=patched(job_handle_h, "  mutable std::string error_text;",
                                                "  mutable std::string error_text;\n  double added_private_state[4] = {};",
                                                "private")), False, ""),
            ("removed", dict(map_body=patched(map_text, "    mofb_env_clone;\n", "", "removed")),
             True, "mofb_env_clone"),
            ("retyped", dict(env_header=patched(env_h, "mofb_env_episode_steps(uint64_t *out",
                                                "mofb_env_episode_steps(uint32_t *out", "retyped"),
                             env_source=patched(env_cpp, "mofb_env_episode_steps(uint64_t* out",
                                                "mofb_env_episode_steps(uint32_t* out", "retyped")),
             True, "mofb_env_episode_steps"),
            ("inserted", dict(env_header=patched(env_h, "  int32_t obs_mode;",
                                                 "  uint32_t inserted_flags;\n  int32_t obs_mode;", "inserted")),
             True, "inserted_flags"),
            ("appended", dict(env_header=patched(env_h, "  uint32_t max_steps;", "  uint32_t max_steps;\n  uint32_t appended;",
                                                 "appended")),
             True, "appended"),
        ]
        appended_declared = "\n[suppress_type]\n  name = mofb_env_options\n  has_data_member_inserted_at = end\n"
        cases.append(("appended, declared in abidiff.suppr", cases[-1][1], False, ""))
        failures = 0
        built = {}  # the copy of each break: "appended" is gated undeclared, then declared
        for name, arguments, must_fail, text in cases:
            declared = appended_declared if "declared" in name else None
            key = name.split(",")[0]
            if key not in built:
                built[key] = variant(key, **arguments)
            rc, report = gate(built[key], declared)
            ok = (rc != 0 and text in report) if must_fail else rc == 0
            summary = next((line for line in report.splitlines() if line.startswith("Functions changes summary")), "")
            verdict = ("flagged" if rc != 0 else "passed") + ("" if ok else "  <-- WRONG")
            print(f"{name:36s} gate exit {rc}: {verdict:8s} {summary}")
            if not ok:
                print(report)
                failures += 1
    if failures:
        print(f"FAIL: the ABI gate got {failures} case(s) wrong")
        return 1
    print("PASS: the ABI gate rejects every deliberate break and accepts private changes")
    return 0


if __name__ == "__main__":
    sys.exit(main(*(pathlib.Path(a).resolve() for a in sys.argv[1:4])))
