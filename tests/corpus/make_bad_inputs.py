#!/usr/bin/env python3
"""The bad-input catalogue (docs/bad-input.md): for every reader, the broken inputs we try and the
exact message each gets. Standard library only.

  make_bad_inputs.py                 writes tests/corpus/bad_inputs/<reader>/* and catalogue.json,
                                     keeping the recorded messages of entries that did not change
  make_bad_inputs.py --record EXE    runs EXE on every entry and records its error line
  make_bad_inputs.py --doc FILE      writes the catalogue as Markdown

The mesh reader's inputs are tests/corpus/bad/ (make_bad_corpus.py). tests/tools/test_bad_inputs.cpp
checks that every entry still gets its recorded line, exit code 2 and nothing else."""
import json, os, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(here, "bad_inputs")
catalogue_path = os.path.join(out, "catalogue.json")

SCENARIO = {"time_step_s": 1e-6, "duration_s": 0.02, "gravity_m_s2": [0, 0, -9.81],
            "contact": {"normal": "linear", "kn_N_m": 1e5, "ks_N_m": 1e5, "friction": 0.5,
                        "damping_ratio": 0.1},
            "walls": [{"type": "plane", "point_m": [0, 0, 0], "normal": [0, 0, 1], "friction": 0.5}],
            "bodies": [{"spheres_m": [[0, 0, 0, 0.01]], "density_kg_m3": 2610,
                        "position_m": [0, 0, 0.0105], "velocity_m_s": [0, 0, -1],
                        "angular_velocity_rad_s": [0, 0, 0]}],
            "output": {"interval_s": 1e-4}}
PROPS = {"particle_density_kg_m3": 2610, "mass_model": "mesh", "spheres_per_clump": 3,
         "contact": {"normal": "linear", "kn_N_m": 6.2e5, "ks_N_m": 6.2e5, "friction": 0.9,
                     "damping_ratio": 0.23, "rolling": {"model": "none"}},
         "wall": {"friction": 0.85}}
with open(os.path.join(here, "..", "..", "scans", "study", "measured.json")) as f:
    MEASURED = json.load(f)
with open(os.path.join(out, "library_base.json")) as f:
    LIBRARY = json.load(f)

# How each reader is invoked: {} is the file; LIB a good library, OUT a scratch folder.
COMMANDS = {
    "mesh": "inspect {}",
    "library": "library show {}",
    "scenario": "simulate {} -o OUT",
    "properties": "experiment wall-friction --library LIB --props {} --particles 5",
    "measured": "calibrate --measured {} --library LIB -o OUT/props.json",
}
EXT = {"library": "json", "scenario": "json", "properties": "json", "measured": "json"}


# What is wrong with each scan of tests/corpus/bad/ (make_bad_corpus.py writes them).
MESH_WHAT = {
    "a_directory.stl": "a folder named like a scan",
    "count_larger_than_file.stl": "binary STL whose header claims one triangle more than it holds",
    "empty.stl": "an empty file",
    "end_header_glued.ply": "PLY whose end_header is glued to other bytes (found by fuzzing: it hung)",
    "flat_zero_volume.off": "a closed surface with no volume (flat)",
    "garbage.obj": "random bytes named .obj",
    "garbage.ply": "random bytes named .ply",
    "garbage.stl": "random bytes named .stl",
    "huge_claimed_count.ply": "PLY header claiming 4e9 vertices",
    "huge_claimed_count.stl": "binary STL header claiming 2^32 - 1 triangles",
    "index_out_of_range.obj": "a face using a vertex that does not exist",
    "index_out_of_range.off": "a face using a vertex that does not exist",
    "index_out_of_range.ply": "a face using a vertex that does not exist",
    "inf_coordinate.ply": "an infinite coordinate",
    "inside_out.stl": "every face pointing inwards",
    "misoriented_face.off": "one face flipped",
    "nan_coordinate.obj": "a NaN coordinate",
    "non_manifold_edge.obj": "an edge shared by three faces",
    "open_mesh.stl": "a missing face (a hole)",
    "stray_header_line.ply": "a PLY header line that is no PLY keyword",
    "truncated_binary.stl": "binary STL cut off half way",
    "two_components.obj": "two separate solids in one file",
    "unknown_extension.xyz": "a file type rockclump does not read",
}


def edited(base, path, value=None, delete=False):
    """A copy of base with the value at path (a list of keys and indices) replaced or deleted."""
    j = json.loads(json.dumps(base))
    node = j
    for k in path[:-1]:
        node = node[k]
    if delete:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return json.dumps(j, indent=1)


def raw(base, path, token):
    """base with the value at path written as the raw token (NaN, 1e999: not JSON numbers)."""
    marker = "\"@@RAW@@\""
    return edited(base, path, "@@RAW@@").replace(marker, token)


def common(base, number_path, name_path, required_key):
    """The broken forms every JSON reader must turn away."""
    text = json.dumps(base, indent=1)
    return [
        ("empty", "an empty file", ""),
        ("truncated", "cut off half way", text[: len(text) // 2]),
        ("binary_garbage", "bytes that are not text", "\x00\x01\x02\xff\xfe garbage"),
        ("top_level_array", "an array where an object belongs", "[1, 2, 3]"),
        ("unknown_key", "a key the format does not have (a typo)",
         edited(base, ["colour"], "red")),
        ("number_as_string", "a number written as a string", edited(base, number_path, "2610")),
        ("nan", "NaN (not JSON)", raw(base, number_path, "NaN")),
        ("infinity", "a number too large for a double", raw(base, number_path, "1e999")),
        ("negative", "a negative physical value", edited(base, number_path, -1.0)),
        ("zero", "a zero physical value", edited(base, number_path, 0.0)),
        ("null", "null for a number", edited(base, number_path, None)),
        ("absurd", "an absurd size (1e30)", edited(base, number_path, 1e30)),
        ("wrong_name_type", "a number where a name belongs", edited(base, name_path, 7)),
        ("missing_key", "a required key left out", edited(base, required_key, delete=True)),
    ]


def entries():
    e = []
    add = lambda reader, name, what, text: e.append((reader, name, what, text))
    # Library.
    for c in common(LIBRARY, ["material", "particle_density_kg_m3"],
                    ["templates", 0, "class"], ["templates", 0, "clumps"]):
        add("library", *c)
    add("library", "wrong_format", "another file's format name", edited(LIBRARY, ["format"], "other"))
    add("library", "future_version", "a newer version", edited(LIBRARY, ["version"], 7))
    add("library", "negative_radius", "a sphere of negative radius",
        edited(LIBRARY, ["templates", 0, "clumps", 0, "spheres_m", 0, 3], -0.001))
    add("library", "asymmetric_inertia", "an inertia tensor that is not symmetric",
        edited(LIBRARY, ["templates", 0, "clumps", 0, "mass_models", "mesh", "inertia_kgm2", 0, 1], 1.0))
    add("library", "wrong_units_key", "a density in g/cm3 under its own key",
        edited(LIBRARY, ["material", "particle_density_g_cm3"], 2.61))
    # Scenario.
    for c in common(SCENARIO, ["contact", "kn_N_m"], ["contact", "normal"], ["duration_s"]):
        add("scenario", *c)
    add("scenario", "wrong_units_key", "kn in N/mm", edited(SCENARIO, ["contact", "kn_N_mm"], 100))
    add("scenario", "unknown_model", "a normal model that does not exist",
        edited(SCENARIO, ["contact", "normal"], "springy"))
    add("scenario", "time_step_too_large", "a time step above the stable limit",
        edited(SCENARIO, ["time_step_s"], 1e-3))
    add("scenario", "body_behind_wall", "a body that starts outside the domain",
        edited(SCENARIO, ["bodies", 0, "position_m"], [0, 0, -0.5]))
    add("scenario", "negative_duration", "a negative duration", edited(SCENARIO, ["duration_s"], -1))
    add("scenario", "duration_too_long", "a duration of more steps than a run may count (1e30 s)",
        edited(SCENARIO, ["duration_s"], 1e30))
    add("scenario", "duration_below_step", "a duration shorter than one time step",
        edited(SCENARIO, ["duration_s"], 1e-7))
    add("scenario", "negative_checkpoint_interval", "a negative checkpoint interval",
        edited(SCENARIO, ["output", "checkpoint_interval_s"], -1))
    add("scenario", "coincident_bodies", "two bodies created at one centre",
        edited(SCENARIO, ["bodies"], SCENARIO["bodies"] * 2))
    add("scenario", "polygon_on_a_line", "a polygon wall whose corners are on one line",
        edited(SCENARIO, ["walls"], [{"type": "polygon", "vertices_m": [[0, 0, 0], [1, 0, 0], [2, 0, 0]]}]))
    add("scenario", "polygon_bent", "a polygon wall that is not flat",
        edited(SCENARIO, ["walls"], [{"type": "polygon",
                                      "vertices_m": [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0.5]]}]))
    add("scenario", "polygon_concave", "a polygon wall that is not convex",
        edited(SCENARIO, ["walls"], [{"type": "polygon",
                                      "vertices_m": [[-1, -1, 0], [1, -1, 0], [0, -0.5, 0], [1, 1, 0], [-1, 1, 0]]}]))
    add("scenario", "mesh_without_area", "a mesh wall whose only triangle has no area",
        edited(SCENARIO, ["walls"], [{"type": "mesh", "triangles_m": [[0, 0, 0, 1, 0, 0, 2, 0, 0]]}]))
    add("scenario", "wall_ends_before_it_starts", "a wall whose end_s is before its start_s",
        edited(SCENARIO, ["walls", 0, "end_s"], -1))
    add("scenario", "density_absurd", "a body of 1e9 kg/m3 (a unit slip)",
        edited(SCENARIO, ["bodies", 0, "density_kg_m3"], 1e9))
    add("scenario", "zero_radius", "a sphere of zero radius",
        edited(SCENARIO, ["bodies", 0, "spheres_m", 0, 3], 0))
    add("scenario", "short_vector", "a position with two components",
        edited(SCENARIO, ["bodies", 0, "position_m"], [0, 0]))
    # Properties.
    for c in common(PROPS, ["contact", "kn_N_m"], ["contact", "normal"], ["contact"]):
        add("properties", *c)
    add("properties", "wrong_units_key", "a density in g/cm3",
        edited(PROPS, ["particle_density_g_cm3"], 2.61))
    add("properties", "unknown_mass_model", "a mass model that does not exist",
        edited(PROPS, ["mass_model"], "heavy"))
    add("properties", "friction_negative", "a negative friction coefficient",
        edited(PROPS, ["contact", "friction"], -0.5))
    add("properties", "damping_above_one", "a damping ratio of 2 (over-critical)",
        edited(PROPS, ["contact", "damping_ratio"], 2.0))
    add("properties", "spring_too_soft", "springs of 1 N/m, too soft to carry a clump's weight",
        edited(json.loads(edited(PROPS, ["contact", "kn_N_m"], 1.0)), ["contact", "ks_N_m"], 1.0))
    add("properties", "shear_spring_unit_slip", "ks in N/m a million times below kn",
        edited(PROPS, ["contact", "ks_N_m"], 0.62))
    add("properties", "hertz_without_modulus", "Hertz-Mindlin without Young's modulus",
        edited(PROPS, ["contact", "normal"], "hertz_mindlin"))
    add("properties", "spheres_not_in_library", "a clump size the library lacks",
        edited(PROPS, ["spheres_per_clump"], 11))
    # Measured data.
    for c in common(MEASURED, ["tests", "fill", "bulk_density_kg_m3", "value"],
                    ["source"], ["material"]):
        add("measured", *c)
    add("measured", "wrong_format", "another file's format name", edited(MEASURED, ["format"], "other"))
    add("measured", "format_number", "a number as the format (found by fuzzing: it crashed)",
        edited(MEASURED, ["format"], 7))
    add("measured", "unknown_test", "a lab test rockclump does not know",
        edited(MEASURED, ["tests", "shear_box"], {"angle_deg": {"value": 30, "uncertainty": 1}}))
    add("measured", "no_lab_test", "the material alone, no lab test to calibrate against",
        edited(MEASURED, ["tests"], delete=True))
    add("measured", "zero_uncertainty", "an uncertainty of zero",
        edited(MEASURED, ["tests", "repose", "angle_deg", "uncertainty"], 0))
    add("measured", "huge_uncertainty", "an uncertainty of 1e308 (its square overflowed)",
        edited(MEASURED, ["tests", "fill", "porosity", "uncertainty"], 1e308))
    add("measured", "negative_uncertainty", "a negative uncertainty",
        edited(MEASURED, ["tests", "repose", "angle_deg", "uncertainty"], -1))
    add("measured", "angle_out_of_range", "an angle of repose of 120 degrees",
        edited(MEASURED, ["tests", "repose", "angle_deg", "value"], 120))
    add("measured", "porosity_above_one", "a porosity of 1.5",
        edited(MEASURED, ["tests", "fill", "porosity", "value"], 1.5))
    return e


def write_inputs():
    # The valid form of each JSON reader's input: the fuzzer's seeds beside the broken ones.
    os.makedirs(os.path.join(out, "valid"), exist_ok=True)
    for name, base in [("scenario", SCENARIO), ("properties", PROPS), ("measured", MEASURED)]:
        with open(os.path.join(out, "valid", name + ".json"), "w") as f:
            json.dump(base, f, indent=1)
            f.write("\n")
    old = {}
    if os.path.exists(catalogue_path):
        with open(catalogue_path) as f:
            old = {(x["reader"], x["name"]): x for x in json.load(f)}
    cat = []
    for reader, name, what, text in entries():
        os.makedirs(os.path.join(out, reader), exist_ok=True)
        rel = os.path.join("bad_inputs", reader, name + "." + EXT[reader])
        with open(os.path.join(here, rel), "w", encoding="latin-1") as f:
            f.write(text)
        entry = {"reader": reader, "name": name, "what": what, "file": rel,
                 "command": COMMANDS[reader]}
        prev = old.get((reader, name))
        if prev and prev.get("file") == rel and "message" in prev:
            entry["message"], entry["exit_code"] = prev["message"], prev.get("exit_code")
        cat.append(entry)
    # The mesh reader: the committed corpus of broken scans.
    for fn in sorted(os.listdir(os.path.join(here, "bad"))):
        name = fn
        entry = {"reader": "mesh", "name": name, "what": MESH_WHAT[fn],
                 "file": os.path.join("bad", fn), "command": COMMANDS["mesh"]}
        prev = old.get(("mesh", name))
        if prev and "message" in prev:
            entry["message"], entry["exit_code"] = prev["message"], prev.get("exit_code")
        cat.append(entry)
    save(cat)


def load():
    with open(catalogue_path) as f:
        return json.load(f)


def save(cat):
    with open(catalogue_path, "w") as f:
        json.dump(cat, f, indent=1)
        f.write("\n")


def record(exe):
    cat = load()
    with tempfile.TemporaryDirectory() as tmp:
        lib = os.path.join(out, "library_base.json")
        for x in cat:
            path = os.path.join(here, x["file"])
            cmd = [exe] + [a.replace("{}", path).replace("LIB", lib).replace("OUT", tmp)
                           for a in x["command"].split()]
            try:
                r = subprocess.run(cmd, capture_output=True, text=True, errors="replace",
                                   timeout=20)
            except subprocess.TimeoutExpired:
                x["exit_code"], x["message"] = -1, "(still running after 20 s)"
                continue
            x["exit_code"] = r.returncode
            # The error line(s) only (progress lines go to stderr too), with the paths of the
            # file, the library and the scratch folder replaced, so the record does not depend on
            # where the checkout is.
            errors = [l for l in r.stderr.splitlines() if l.startswith("error: ")]
            x["message"] = ("\n".join(errors).replace(path, "FILE").replace(tmp, "OUT")
                            .replace(lib, "LIB"))
    save(cat)


def doc(path):
    cat = load()
    titles = {"mesh": "Scans (STL, PLY, OBJ, OFF): `rockclump inspect`",
              "library": "Clump libraries: `rockclump library show` (and every command that reads one)",
              "scenario": "Scenarios: `rockclump simulate`",
              "properties": "Properties files: `rockclump experiment`, `sweep`, `measure`",
              "measured": "Measured-data files: `rockclump calibrate`, `diagnose`, `run --measured`"}
    lines = ["# Bad input: what each reader is given and what it says", "",
             "Generated from `tests/corpus/bad_inputs/catalogue.json` by",
             "`tests/corpus/make_bad_inputs.py --doc docs/bad-input.md`; `tests/tools/test_bad_inputs.cpp`",
             "runs every entry and requires exactly this line, exit code 2, and no output file.",
             "FILE stands for the file's path, LIB for a good library's, OUT for an output folder. The inputs are in `tests/corpus/bad_inputs/<reader>/`",
             "(scans: `tests/corpus/bad/`).", ""]
    for reader in ["mesh", "library", "scenario", "properties", "measured"]:
        rows = [x for x in cat if x["reader"] == reader]
        lines += ["## " + titles[reader] + " (%d inputs)" % len(rows), "",
                  "| input | what is wrong | message |", "|---|---|---|"]
        for x in rows:
            msg = x.get("message", "(not recorded)").replace("|", "\\|")
            lines.append("| `%s` | %s | `%s` |" % (os.path.basename(x["file"]), x["what"], msg))
        lines.append("")
    with open(path, "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--record":
        record(sys.argv[2])
    elif len(sys.argv) == 3 and sys.argv[1] == "--doc":
        doc(sys.argv[2])
    else:
        write_inputs()
