#!/usr/bin/python3
"""Checks that every #include "multiarm/..." looks down the layers (issue #13).

usage: check_include_order.py ROOT

Modules, lowest first: core < kinematics < trajectory < scene < collision < planning < io < cli.
A file of module M (include/multiarm/M/, src/M/, tests/M/) may include headers of M and of the
modules below it. Inside planning (include/multiarm/planning/, src/planning/), layers, lowest
first: types < certification < smoothing < ompl < repair < fixed_paths < strategies
(time_adjustment, path_modification, reactive: one folder each, none includes another) <
facade (the files at the planning root) < survey (a survey's transitions are problems for the facade)
< ompl_planners; a library file may include its own
layer and the layers below. types, certification and smoothing include no OMPL header. No
header includes itself through a chain of headers (no include loop). Tests follow the module
order only (a test may set up with the facade). Namespaces nest like the folders: a planning file
of layer folder L (library or test) declares its code in multiarm::planning::L (the facade's files in
multiarm::planning); a block of another planning namespace may only forward-declare (`struct X;`).
Prints every violation; exit 1 if any.
"""
import os
import re
import sys

MODULES = ["core", "kinematics", "trajectory", "scene", "collision", "planning", "io", "cli"]
LAYERS = {"types": 0, "certification": 1, "smoothing": 2, "ompl": 3, "repair": 4, "fixed_paths": 5,
          "time_adjustment": 6, "path_modification": 6, "reactive": 6, "": 7, "survey": 8,
          "ompl_planners": 9}
NO_OMPL_BELOW = LAYERS["ompl"]
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')
NAMESPACE = re.compile(r'^namespace multiarm::planning(?:::(\w+))? \{', re.M)
FORWARD_ONLY = re.compile(r'^(\s*((struct|class) \w+;)?\s*(//.*)?)$')


def namespace_errors(rel, text, layer):
    """Blocks of multiarm::planning[::X] in a file of planning layer folder `layer`."""
    errors = []
    for m in NAMESPACE.finditer(text):
        name = m.group(1) or ""
        if name == layer:
            continue
        body = text[m.end():].split("\n}", 1)[0].split("\n")[1:]
        if all(FORWARD_ONLY.match(line) for line in body):
            continue
        line = text.count("\n", 0, m.start()) + 1
        errors.append("%s:%d: code of planning/%s in namespace multiarm::planning%s (expected %s)" %
                      (rel, line, layer or "(facade)", "::" + name if name else "",
                       "multiarm::planning" + ("::" + layer if layer else "")))
    return errors


def classify(rel):
    """(kind, module, planning layer folder) of a path relative to ROOT, or None."""
    parts = rel.split("/")
    if parts[0] == "include" and len(parts) > 3 and parts[1] == "multiarm":
        kind, rest = "lib", parts[2:]
    elif parts[0] == "src" and len(parts) > 2:
        kind, rest = "lib", parts[1:]
    elif parts[0] == "tests" and len(parts) > 2:
        kind, rest = "test", parts[1:]
    else:
        return None
    if rest[0] not in MODULES:
        return None
    layer = rest[1] if rest[0] == "planning" and len(rest) > 2 else ""
    return kind, rest[0], layer


def header_key(target):
    """(module, layer) of an included "multiarm/..." header, or None."""
    parts = target.split("/")
    if len(parts) < 3 or parts[0] != "multiarm" or parts[1] not in MODULES:
        return None
    return parts[1], (parts[2] if parts[1] == "planning" and len(parts) > 3 else "")


def main(root):
    errors = []
    graph = {}  # header "multiarm/..." -> headers it includes
    for top in ("include", "src", "tests"):
        for folder, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if not name.endswith((".hpp", ".cpp", ".h")):
                    continue
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, root).replace(os.sep, "/")
                where = classify(rel)
                if where is None:
                    continue
                kind, module, layer = where
                if module == "planning" and kind == "lib" and layer not in LAYERS:
                    errors.append("%s: planning folder '%s' is not a known layer" % (rel, layer))
                    continue
                includes = []
                with open(path, encoding="utf-8") as f:
                    text = f.read()
                if module == "planning":
                    errors += namespace_errors(rel, text, layer)
                for number, line in enumerate(text.split("\n"), 1):
                    m = INCLUDE.match(line)
                    if not m:
                        continue
                    quote, target = m.groups()
                    if quote == "<" and target.startswith("ompl/") and module == "planning" and \
                            kind == "lib" and LAYERS[layer] < NO_OMPL_BELOW:
                        errors.append("%s:%d: planning/%s includes OMPL (<%s>)" % (rel, number, layer, target))
                    if quote != '"':
                        continue
                    key = header_key(target)
                    if key is None:
                        continue
                    includes.append(target)
                    to_module, to_layer = key
                    if MODULES.index(to_module) > MODULES.index(module):
                        errors.append("%s:%d: %s includes %s (module %s above %s)" %
                                      (rel, number, module, target, to_module, module))
                    elif kind == "lib" and module == "planning" == to_module:
                        if to_layer not in LAYERS:
                            errors.append("%s:%d: unknown planning layer in %s" % (rel, number, target))
                        elif LAYERS[to_layer] > LAYERS[layer] or \
                                (LAYERS[to_layer] == LAYERS[layer] and to_layer != layer):
                            errors.append("%s:%d: planning/%s includes %s (layer %s is not below)" %
                                          (rel, number, layer or "(facade)", target, to_layer or "(facade)"))
                if rel.startswith("include/"):
                    graph[rel[len("include/"):]] = includes
    # Include loops among the headers.
    state = {}

    def visit(node, stack):
        state[node] = 1
        stack.append(node)
        for nxt in graph.get(node, []):
            if state.get(nxt) == 1:
                errors.append("include loop: " + " -> ".join(stack[stack.index(nxt):] + [nxt]))
            elif nxt in graph and state.get(nxt) is None:
                visit(nxt, stack)
        stack.pop()
        state[node] = 2

    for node in sorted(graph):
        if state.get(node) is None:
            visit(node, [])
    for e in errors:
        print(e)
    print("include order: %d violation(s) in %s" % (len(errors), root))
    return 1 if errors else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1]))
