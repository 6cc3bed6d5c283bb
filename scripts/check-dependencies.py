#!/usr/bin/env python3
"""Checks the module dependency rule of docs/architecture.md against the source tree.

The one source of the rule is the table under "## Modules (bottom to top)" in
docs/architecture.md: one row per code folder (a core module, the plugins, the plugin tests, the
benchmarks), bottom to top, with the folders it may include. A folder may include itself and,
transitively, what the folders it names may include; a row may name only rows above it, so the
order is a real bottom-to-top order and has no cycle. The table "Allowed exceptions" below it
lists single includes that break the rule on purpose, each with its reason.

Checked:
  - every `#include "reconplan/..."` / `<reconplan/...>` in core/, plugins/, bench/ (if
    present), tests/ and the plugin folders under tests/ (one whose CMakeLists.txt calls
    reconplan_add_plugin) names a module the including folder may include;
  - the suite under tests/ (outside those plugin folders) includes no plugin's files;
  - no plugin includes another plugin's files (a relative path out of its folder, or a header
    that only another plugin's folder has);
  - every folder under core/reconplan/ has a row (a new module must be placed in the order), the
    rows' libraries match core/CMakeLists.txt (RECONPLAN_CORE_MODULES is reconplan_core, a
    folder with its own CMakeLists.txt is reconplan_<folder>, cli is the executable), and a
    module's library links (reconplan_add_module LIBS, transitively) every library it may include;
  - every path docs/architecture.md cites exists in the repository.

Folders are found on disk, so moving files between modules or adding one needs no edit here.
Exits 1 with one "file:line: rule" line per violation, 0 when the tree follows the rule.

  scripts/check-dependencies.py              # the repository this script is in
  scripts/check-dependencies.py --root DIR   # another checkout (the tests use a planted copy)
"""

import argparse
import glob
import os
import re
import sys

DOC = "docs/architecture.md"
MODULES_HEADING = "## Modules (bottom to top)"
EXCEPTIONS_HEADING = "### Allowed exceptions"
SOURCE_SUFFIXES = (".h", ".hpp", ".cpp", ".cu", ".cuh", ".in")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')
BACKTICKED = re.compile(r"`([^`]+)`")

# Rows of the table that are not core modules: what a file belongs to when it lies outside
# core/reconplan/. A plugin file is a test file when its name says so or it lies in a tests/ folder.
PLUGINS_ROW = "plugins/<kind>/<name>"
PLUGIN_TESTS_ROW = "plugins/<kind>/<name> tests"
BENCH_ROW = "bench"
TESTS_ROW = "tests"


class Violation(Exception):
    pass


def table_after(lines, heading):
    """Rows (lists of cell strings) of the first markdown table after `heading`, with line numbers."""
    try:
        start = next(i for i, line in enumerate(lines) if line.strip() == heading)
    except StopIteration:
        raise Violation(f"{DOC}: no section '{heading}' (the dependency table lives there)")
    rows = []
    for number, line in enumerate(lines[start + 1 :], start + 2):
        stripped = line.strip()
        if stripped.startswith("|"):
            cells = [cell.strip() for cell in stripped.strip("|").split("|")]
            if not all(set(cell) <= set("-: ") for cell in cells):
                rows.append((number, cells))
        elif rows or stripped.startswith("#"):
            break
    if len(rows) < 2:
        raise Violation(f"{DOC}: the table after '{heading}' is missing")
    return rows[0][1], rows[1:]


def ticked(cell):
    return BACKTICKED.findall(cell)


class Rules:
    """The table of docs/architecture.md: rows bottom to top, what each may include, exceptions."""

    def __init__(self, root):
        with open(os.path.join(root, DOC), encoding="utf-8") as f:
            self.lines = f.read().splitlines()
        header, rows = table_after(self.lines, MODULES_HEADING)
        columns = [cell.lower() for cell in header]
        for needed in ("folder", "library", "may include"):
            if needed not in columns:
                raise Violation(f"{DOC}: the table after '{MODULES_HEADING}' needs a column '{needed}'")
        folder_col, library_col, include_col = (columns.index(c) for c in ("folder", "library", "may include"))
        self.order = []  # row names, bottom to top
        self.library = {}
        self.allowed = {}  # row → set of modules it may include (transitive, with itself)
        for number, cells in rows:
            folder_tokens = ticked(cells[folder_col])
            if not folder_tokens:
                raise Violation(f"{DOC}:{number}: a row needs its folder in backticks")
            name = folder_tokens[0] + (" tests" if cells[folder_col].endswith("tests") else "")
            allowed = {name}
            for dependency in ticked(cells[include_col]):
                if dependency not in self.allowed:
                    raise Violation(
                        f"{DOC}:{number}: `{name}` may include `{dependency}`, which is not a row above it "
                        "(rows are bottom to top: a module includes only modules below it)")
                allowed |= self.allowed[dependency]
            self.order.append(name)
            self.library[name] = " ".join(ticked(cells[library_col]))
            self.allowed[name] = allowed
        self.exceptions = {}  # (file, include as written) → line of its row
        self.used_exceptions = set()
        if any(line.strip() == EXCEPTIONS_HEADING for line in self.lines):
            header, rows = table_after(self.lines, EXCEPTIONS_HEADING)
            for number, cells in rows:
                tokens = [ticked(cell) for cell in cells[:2]]
                if not all(tokens):
                    raise Violation(f"{DOC}:{number}: an exception names a file and what it includes, in backticks")
                self.exceptions[(tokens[0][0], tokens[1][0])] = number

    def excuses(self, path, header):
        if (path, header) in self.exceptions:
            self.used_exceptions.add((path, header))
            return True
        return False


def source_files(root, top):
    for directory, subdirs, files in os.walk(os.path.join(root, top)):
        subdirs.sort()
        for name in sorted(files):
            if name.endswith(SOURCE_SUFFIXES):
                yield os.path.relpath(os.path.join(directory, name), root)


def includes(root, path):
    with open(os.path.join(root, path), encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            match = INCLUDE.match(line)
            if match:
                yield number, match.group(1), match.group(2)


def plugin_folders(root):
    """The plugin folders: every plugins/<kind>/<name> (as the top-level CMakeLists.txt adds them)
    and every other folder whose CMakeLists.txt calls reconplan_add_plugin() (tests/example_plugins)."""
    folders = set(os.path.relpath(path, root) for path in glob.glob(os.path.join(glob.escape(root), "plugins", "*", "*"))
                  if os.path.isdir(path))
    for top in ("tests", "bench", "examples"):
        for directory, _, files in os.walk(os.path.join(root, top)):
            if "CMakeLists.txt" in files:
                with open(os.path.join(directory, "CMakeLists.txt"), encoding="utf-8", errors="replace") as f:
                    if re.search(r"^\s*reconplan_add_plugin\s*\(", f.read(), re.MULTILINE):
                        folders.add(os.path.relpath(directory, root))
    return sorted(folders)


def is_test_file(path, plugin):
    inside = path[len(plugin) + 1 :].split("/")
    name = inside[-1]
    return "tests" in inside[:-1] or "_test." in name or name.startswith("test_")


def unit_of(path, plugins):
    """The table row a file belongs to, and its plugin folder (None outside a plugin)."""
    parts = path.split("/")
    plugin = next((folder for folder in plugins if path.startswith(folder + "/")), None)
    if plugin:
        return (PLUGIN_TESTS_ROW if is_test_file(path, plugin) else PLUGINS_ROW), plugin
    if parts[0] == "core" and len(parts) > 3 and parts[1] == "reconplan":
        return parts[2], None
    if parts[0] == "bench":
        return BENCH_ROW, None
    if parts[0] == "tests":
        return TESTS_ROW, None
    return None, None


def check_module_rows(root, rules, problems):
    core_cmake = os.path.join(root, "core/CMakeLists.txt")
    with open(core_cmake, encoding="utf-8") as f:
        match = re.search(r"set\(RECONPLAN_CORE_MODULES([^)]*)\)", f.read())
    core_modules = set(match.group(1).split()) if match else set()
    modules_dir = os.path.join(root, "core/reconplan")
    for folder in sorted(os.listdir(modules_dir)):
        if not os.path.isdir(os.path.join(modules_dir, folder)):
            continue
        if folder not in rules.allowed:
            problems.append(
                f"core/reconplan/{folder}: a module without a row in the table under '{MODULES_HEADING}' "
                f"of {DOC}: add it where it belongs bottom to top, with what it may include")
            continue
        if folder in core_modules:
            expected = "reconplan_core"
        elif folder == "cli":
            expected = "reconplan"
        elif os.path.exists(os.path.join(modules_dir, folder, "CMakeLists.txt")):
            expected = f"reconplan_{folder}"
        else:
            expected = None
        if expected and rules.library[folder] != expected:
            problems.append(
                f"{DOC}: the table says `{folder}` is in `{rules.library[folder]}`, core/CMakeLists.txt builds "
                f"it into `{expected}`")
    for name in rules.order:
        if " " not in name and "/" not in name and name not in (BENCH_ROW, TESTS_ROW) and name not in os.listdir(modules_dir):
            problems.append(f"{DOC}: the table has a row `{name}`, but there is no folder core/reconplan/{name}")
    check_module_links(root, rules, problems)


def module_links(root):
    """reconplan_<module> → the reconplan_* libraries its reconplan_add_module() call links."""
    links = {}
    for path in glob.glob(os.path.join(glob.escape(root), "core", "reconplan", "*", "CMakeLists.txt")):
        with open(path, encoding="utf-8") as f:
            match = re.search(r"reconplan_add_module\(\s*NAME\s+(\w+)([^)]*)\)", f.read())
        if match:
            links[f"reconplan_{match.group(1)}"] = set(re.findall(r"\breconplan_\w+", match.group(2)))
    return links


def check_module_links(root, rules, problems):
    """A module may include only what its library links: the table and the build agree."""
    links = module_links(root)

    def linked(library, seen=()):
        found = {library, "reconplan_core"}
        for dependency in links.get(library, ()):
            if dependency not in seen:
                found |= linked(dependency, seen + (library,))
        return found

    for name in rules.order:
        library = rules.library[name]
        if library not in links:
            continue
        have = linked(library)
        for module in sorted(rules.allowed[name]):
            needed = rules.library.get(module)
            if needed and needed.startswith("reconplan_") and needed not in have:
                problems.append(
                    f"{DOC}: the table lets `{name}` include `{module}` (in `{needed}`), but "
                    f"core/reconplan/{name}/CMakeLists.txt does not link `{needed}` (add it to LIBS there or "
                    "change the row)")


def other_plugin_header(root, plugins, plugin, header):
    """The other plugin folder that has `header` (reached through its include directory), if any."""
    return next((folder for folder in plugins
                 if folder != plugin and os.path.isfile(os.path.join(root, folder, header))), None)


def check_plugin_include(root, plugins, path, plugin, header, problems, where, rules):
    directory = os.path.dirname(path)
    resolved = os.path.normpath(os.path.join(directory, header))
    for candidate in (resolved, os.path.normpath(os.path.join(plugin, header))):
        if os.path.isfile(os.path.join(root, candidate)):
            if candidate.startswith(plugin + "/"):
                return  # its own file
            owner = next((folder for folder in plugins if candidate.startswith(folder + "/")), None)
            if owner and not rules.excuses(path, header):
                problems.append(f"{where}: includes `{candidate}` of another plugin: a plugin includes only its own "
                                "files and core headers (share code through core/reconplan)")
            return
    owner = other_plugin_header(root, plugins, plugin, header)
    if owner and not rules.excuses(path, header):
        problems.append(f"{where}: includes `{header}` of the plugin {owner}: a plugin includes only its own files "
                        "and core headers (share code through core/reconplan)")


def check_suite_include(root, plugins, path, header, problems, where, rules):
    """The suite under tests/ reaches plugins through the registry: no plugin file, by a relative path
    or through a plugin's include directory (a plugin's own tests live beside it)."""
    resolved = os.path.normpath(os.path.join(os.path.dirname(path), header))
    if os.path.isfile(os.path.join(root, resolved)):
        owner = next((folder for folder in plugins if resolved.startswith(folder + "/")), None)
    else:
        owner = other_plugin_header(root, plugins, None, header)
    if owner and not rules.excuses(path, header):
        problems.append(f"{where}: the test suite includes `{header}` of the plugin {owner}: tests under tests/ use "
                        "plugins through the registry (put a test of the plugin's internals beside the plugin)")


def check_includes(root, rules, problems):
    plugins = plugin_folders(root)
    scanned = ["core", "plugins", "bench", "tests"]
    for top in scanned:
        if not os.path.isdir(os.path.join(root, top)):
            continue
        for path in source_files(root, top):
            unit, plugin = unit_of(path, plugins)
            if unit is None:
                continue
            allowed = rules.allowed.get(unit)
            if allowed is None:
                problems.append(f"{path}: its folder has no row in the table under '{MODULES_HEADING}' of {DOC}")
                continue
            for number, _, header in includes(root, path):
                where = f"{path}:{number}"
                parts = header.split("/")
                if parts[0] == "reconplan" and len(parts) > 2:
                    module = parts[1]
                    if module not in allowed and not rules.excuses(path, header):
                        problems.append(
                            f"{where}: `{unit}` includes `{header}` of the module `{module}`, which is not below it "
                            f"(it may include: {', '.join(m for m in rules.order if m in allowed and m != unit)}; "
                            f"the rule and the order are in {DOC}, '{MODULES_HEADING}')")
                elif plugin:
                    check_plugin_include(root, plugins, path, plugin, header, problems, where, rules)
                elif unit == TESTS_ROW:
                    check_suite_include(root, plugins, path, header, problems, where, rules)


def cited_paths(lines):
    """(line number, path) for every backticked token of the document that names a repository path."""
    for number, line in enumerate(lines, 1):
        for token in BACKTICKED.findall(line):
            token = token.strip().rstrip(",.;:")
            if " " in token or token.startswith(("-", "../", "<build>/", "<prefix>/", "$")) or "=" in token:
                continue
            if "/" in token or re.search(r"\.(h|cpp|cu|cuh|cmake|py|sh|md)$", token) or token == "CMakeLists.txt":
                yield number, token


def file_names(root):
    """Names of the files in the repository's folders (not in build trees), for bare file names."""
    names = set(os.listdir(root))
    for top in ("core", "plugins", "bench", "tests", "scripts", "cmake", "docs", "configs"):
        for _, _, files in os.walk(os.path.join(root, top)):
            names.update(files)
    return names


def path_exists(root, token, names):
    pattern = re.sub(r"<[^>]*>", "*", token.rstrip("/"))
    if "/" not in pattern:  # a bare file name: somewhere in the tree
        return pattern in names
    return any(glob.glob(os.path.join(glob.escape(root), prefix + pattern))
               for prefix in ("", "core/", "core/reconplan/", "docs/"))


def check_cited_paths(root, rules, problems):
    names = file_names(root)
    for number, token in cited_paths(rules.lines):
        if not path_exists(root, token, names):
            problems.append(
                f"{DOC}:{number}: cites `{token}`, which is not in the repository (paths are from the repository "
                "root, core/, core/reconplan/ or docs/; write build outputs as `<build>/...`)")


def check(root):
    problems = []
    try:
        rules = Rules(root)
    except Violation as error:
        return [str(error)]
    check_module_rows(root, rules, problems)
    check_includes(root, rules, problems)
    check_cited_paths(root, rules, problems)
    for (path, header), number in sorted(rules.exceptions.items()):
        if (path, header) not in rules.used_exceptions:
            problems.append(f"{DOC}:{number}: the exception for `{path}` including `{header}` excuses nothing "
                            "any more: remove its row")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                        help="the checkout to check (default: the one this script is in)")
    args = parser.parse_args()
    problems = check(os.path.abspath(args.root))
    for problem in problems:
        print(problem)
    if problems:
        print(f"check-dependencies: {len(problems)} violation(s) of the module rule ({DOC})", file=sys.stderr)
        return 1
    print("check-dependencies: every include follows the module order of " + DOC)
    return 0


if __name__ == "__main__":
    sys.exit(main())
