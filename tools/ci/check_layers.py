#!/usr/bin/env python3
"""The layering check (docs/architecture.md): every library may include and link only the
libraries the table below allows, and links exactly the Mien libraries it includes.

  tools/ci/check_layers.py [ROOT]

Prints one line per offence, "path:line: ..." for includes, and exits 1 when there is any.
"""
import os
import re
import sys

# Library -> (folder, the Mien libraries it may use directly). Folders nest: a file belongs to the
# library of the longest folder that holds it. The order is the dependency order.
LAYERS = {
    "mien_base":       ("base", []),
    "mien_timeline":   ("timeline", ["mien_base"]),
    "mien_grammar":    ("grammar", []),
    "mien_syntax":     ("grammar/syntax", ["mien_base", "mien_grammar"]),
    "mien_dictionary": ("dictionary", ["mien_syntax", "mien_timeline", "mien_base"]),
    "mien_greta":      ("dictionary/greta", ["mien_dictionary", "mien_base"]),
    "mien_format":     ("grammar/format", ["mien_syntax", "mien_base"]),
    "mien_timing":     ("timing", ["mien_syntax", "mien_timeline", "mien_base"]),
    "mien_compiler":   ("compiler", ["mien_dictionary", "mien_timing", "mien_syntax", "mien_timeline", "mien_base"]),
    "mien_interop":    ("interop", ["mien_timeline", "mien_base"]),
    "mien_runtime":    ("runtime", ["mien_timeline", "mien_base"]),
    "mien_gltf":       ("runtime/gltf", ["mien_runtime", "mien_interop", "mien_timeline", "mien_base"]),
    "mien_preview":    ("runtime/preview", ["mien_runtime", "mien_timeline", "mien_base"]),
    "mien_lsp":        ("tools/lsp", ["mien_compiler", "mien_dictionary", "mien_timing", "mien_syntax", "mien_format",
                                      "mien_timeline", "mien_base"]),
    "mien":            ("tools/mien", ["mien_compiler", "mien_interop", "mien_dictionary", "mien_greta", "mien_timing", "mien_syntax",
                                       "mien_timeline", "mien_base", "mien_runtime", "mien_gltf", "mien_preview", "mien_format", "mien_lsp"]),
}
# What an include names: mien/<lib>/... for public headers; the generated parser for mien_grammar.
HEADER_LIB = {"base": "mien_base", "timeline": "mien_timeline", "syntax": "mien_syntax",
              "dictionary": "mien_dictionary", "greta": "mien_greta", "timing": "mien_timing",
              "compiler": "mien_compiler", "interop": "mien_interop", "runtime": "mien_runtime", "gltf": "mien_gltf", "preview": "mien_preview",
              "format": "mien_format", "lsp": "mien_lsp"}
GRAMMAR_HEADERS = {"MienLexer.h", "MienParser.h", "antlr4-runtime.h"}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')
LINK_CALL = re.compile(r'(?:mien_library|add_executable|target_link_libraries)\s*\(\s*([A-Za-z0-9_]+)([^)]*)\)', re.S)


def library_of(path):
    best = None
    for lib, (folder, _) in LAYERS.items():
        if path.startswith(folder + "/") and (best is None or len(folder) > len(LAYERS[best][0])):
            best = lib
    return best


def included_library(header):
    if header in GRAMMAR_HEADERS:
        return "mien_grammar"
    parts = header.split("/")
    if len(parts) >= 3 and parts[0] == "mien" and parts[1] in HEADER_LIB:
        return HEADER_LIB[parts[1]]
    return None


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
    problems = []
    includes = {lib: set() for lib in LAYERS}
    for lib, (folder, _) in LAYERS.items():
        for dirpath, _, files in os.walk(os.path.join(root, folder)):
            for name in sorted(files):
                if not name.endswith((".h", ".cpp", ".def")):
                    continue
                full = os.path.join(dirpath, name)
                rel = os.path.relpath(full, root)
                if library_of(rel) != lib:
                    continue
                with open(full, encoding="utf-8", errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        header = m.group(1)
                        if re.match(r"(compiler|dictionary|runtime|tools|tests|base|timeline|timing|interop|grammar)/", header):
                            problems.append(f"{rel}:{number}: includes '{header}' by its path in the tree; "
                                            "include a library's public header as \"mien/<lib>/...\"")
                            continue
                        used = included_library(header)
                        if used is None or used == lib:
                            continue
                        includes[lib].add(used)
                        if used not in LAYERS[lib][1]:
                            allowed = ", ".join(LAYERS[lib][1]) or "no other Mien library"
                            problems.append(f"{rel}:{number}: includes '{header}' ({used}), which {lib} may not use "
                                            f"(allowed: {allowed})")
    # Links, from the CMakeLists.txt of each library's folder.
    for lib, (folder, allowed) in LAYERS.items():
        cmake = os.path.join(root, folder, "CMakeLists.txt")
        if lib == "mien_grammar" or not os.path.exists(cmake):
            continue
        text = open(cmake, encoding="utf-8").read()
        links = set()
        for m in LINK_CALL.finditer(text):
            if m.group(1) == lib:
                links.update(w for w in re.findall(r"\bmien_[a-z_]+\b", m.group(2)) if w in LAYERS)
        rel = os.path.relpath(cmake, root)
        for extra in sorted(links - set(allowed)):
            problems.append(f"{rel}: {lib} links {extra}, which the layering table does not allow")
        for unused in sorted(links - includes[lib] - {"mien_grammar"} if lib != "mien_syntax" else links - includes[lib]):
            problems.append(f"{rel}: {lib} links {unused} but includes none of its headers")
        for missing in sorted(includes[lib] - links):
            problems.append(f"{rel}: {lib} includes headers of {missing} but does not link it")
    for p in problems:
        print(p)
    if problems:
        print(f"layering: {len(problems)} problem(s); the table is in tools/ci/check_layers.py and docs/architecture.md")
        return 1
    print(f"layering: {len(LAYERS)} libraries, every include and link allowed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
