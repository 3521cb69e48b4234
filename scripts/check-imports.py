#!/usr/bin/env python3
"""Fails when the Rust source files of a crate import from one another in a circle.

    python3 scripts/check-imports.py [CRATE_SRC_DIR ...]     (default: core/src wasm/src)

Each file is a node. A file depends on another when it names an item defined there
through a `crate::`, `super::` or `self::` path, in a `use` declaration (nested braces
included) or inline in the code. A name reached through a module's re-export
(`use crate::lti::StateSpace`, defined in `lti/ss.rs` and re-exported by `lti/mod.rs`)
counts as a dependency on the file that defines it, so a facade module that re-exports
its children does not tie itself into a circle with them; the `pub use` lines of a
facade (`mod.rs`, `lib.rs`) declare public paths and are not dependencies of it. A glob (`use super::*`) or a
module named as a whole (`use crate::h2;`) depends on that module's own file.

Prints every circle (its files, and per edge the names that tie it) and exits with 1 if
there is one; exits with 0 and one summary line otherwise.
"""

import os
import re
import sys

ITEM = re.compile(
    r"^\s*(?:pub(?:\([^)]*\))?\s+)?(?:(?:async|const|unsafe|extern\s+\"C\")\s+)*"
    r"(?:struct|enum|fn|trait|type|const|static|union|mod|macro_rules!)\s+(\w+)",
    re.M,
)
USE = re.compile(r"\b(?:pub(?:\([^)]*\))?\s+)?use\s+([^;]+);", re.S)
INLINE = re.compile(r"\b(?:crate|super|self)(?:\s*::\s*\w+)+")
REEXPORT = re.compile(r"\bpub(?:\([^)]*\))?\s+use\s+([^;]+);", re.S)


def strip_comments(text):
    """The code without comments and string literals (so paths in docs are not read)."""
    text = re.sub(r'"(?:\\.|[^"\\])*"', '""', text)
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def module_files(root):
    """{module path tuple: file} for every .rs file under root (lib.rs or main.rs is ())."""
    modules = {}
    for directory, _, names in os.walk(root):
        for name in names:
            if not name.endswith(".rs"):
                continue
            path = os.path.join(directory, name)
            parts = os.path.relpath(path, root)[:-3].split(os.sep)
            if parts[0] == "bin":
                continue  # binaries are crates of their own
            if parts[-1] == "mod" or parts == ["lib"] or parts == ["main"]:
                parts = parts[:-1]
            modules[tuple(parts)] = path
    return modules


def expand(tree):
    """`a::{b, c::{d, e}}` as the list of paths [[a, b], [a, c, d], [a, c, e]]."""
    tree = re.sub(r"\s+", "", re.sub(r"\s+as\s+\w+", "", tree))
    paths = []
    if "{" not in tree:
        return [[s for s in tree.split("::") if s]]
    head, body = tree.split("{", 1)
    body = body[: body.rindex("}")]
    prefix = [s for s in head.split("::") if s]
    pieces, depth, start = [], 0, 0
    for i, ch in enumerate(body):
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        elif ch == "," and depth == 0:
            pieces.append(body[start:i])
            start = i + 1
    pieces.append(body[start:])
    for piece in pieces:
        if piece:
            paths.extend(prefix + p for p in expand(piece))
    return paths


class Crate:
    def __init__(self, root):
        self.root = root
        self.modules = module_files(root)
        self.code = {}
        self.defined = {}
        for module, path in self.modules.items():
            with open(path, encoding="utf-8") as f:
                code = strip_comments(f.read())
            self.code[path] = code
            self.defined[path] = set(ITEM.findall(code))

    def descendants(self, module):
        return [p for m, p in self.modules.items() if m[: len(module)] == module]

    def definer(self, module, name, seen=None):
        """The file that defines `name` reached as `module::name`, following re-exports."""
        seen = seen or set()
        if (module, name) in seen or module not in self.modules:
            return None
        seen.add((module, name))
        path = self.modules[module]
        if name in self.defined[path]:
            return path
        for tree in REEXPORT.findall(self.code[path]):
            for target in expand(tree):
                if target and target[-1] in (name, "*"):
                    resolved = self.resolve(module, target, seen)
                    if resolved:
                        return resolved[0]
        # A re-export by a path this reader does not follow: the unique definer below.
        found = [p for p in self.descendants(module) if name in self.defined[p]]
        return found[0] if len(found) == 1 else None

    def resolve(self, module, segments, seen=None):
        """(file, name) a path written in `module` leads to, or None (external crate)."""
        segments = [s for s in segments if s]
        if not segments:
            return None
        head, rest = segments[0], segments[1:]
        if head == "crate":
            base = ()
        elif head in ("super", "self"):
            base = module
            while segments and segments[0] in ("super", "self"):
                if segments[0] == "super":
                    base = base[:-1]
                segments = segments[1:]
            rest = segments
        else:
            local = module + (head,)
            if local not in self.modules:
                return None
            base, rest = local, segments[1:]
        while rest and base + (rest[0],) in self.modules:
            base, rest = base + (rest[0],), rest[1:]
        if not rest or rest[0] in ("*", "self"):
            return (self.modules[base], "*") if base in self.modules else None
        path = self.definer(base, rest[0], seen)
        return (path, rest[0]) if path else None

    def edges(self):
        """{(from file, to file): {names}} for every dependency between two files."""
        found = {}
        for module, path in self.modules.items():
            code = self.code[path]
            for start, end, inner in inline_modules(code, module):
                self.add_edges(found, path, inner, code[start:end])
            outer = without_inline_modules(code)
            if os.path.basename(path) in FACADES:
                outer = REEXPORT.sub("", outer)  # a facade's re-exports name public paths
            self.add_edges(found, path, module, outer)
        return found

    def add_edges(self, found, path, module, code):
        """The dependencies of `code`, written in `module` of file `path`, into `found`."""
        paths = [p for tree in USE.findall(code) for p in expand(tree)]
        paths += [re.sub(r"\s+", "", m).split("::") for m in INLINE.findall(USE.sub("", code))]
        for segments in paths:
            if not segments or segments[0] not in ("crate", "super", "self") and (
                module + (segments[0],) not in self.modules
            ):
                continue
            target = self.resolve(module, segments)
            if target and target[0] != path:
                found.setdefault((path, target[0]), set()).add(target[1])


FACADES = ("mod.rs", "lib.rs")
INLINE_MOD = re.compile(r"\bmod\s+(\w+)\s*\{")


def closing_brace(code, opening):
    """The index just past the brace that closes the one at `opening`."""
    depth = 0
    for i in range(opening, len(code)):
        if code[i] == "{":
            depth += 1
        elif code[i] == "}":
            depth -= 1
            if depth == 0:
                return i + 1
    return len(code)


def inline_modules(code, module):
    """(start, end, module path) of each `mod name { … }` in `code` (nested ones too)."""
    result = []
    for m in INLINE_MOD.finditer(code):
        end = closing_brace(code, m.end() - 1)
        body = code[m.end() : end - 1]
        inner = module + (m.group(1),)
        nested = inline_modules(body, inner)
        result.extend((m.end() + a, m.end() + b, p) for a, b, p in nested)
        result.append((m.end(), end - 1, inner))
    return [r for r in result if not any(o[0] < r[0] and r[1] <= o[1] and o[2] == r[2][:-1] for o in result)] or result


def without_inline_modules(code):
    """`code` with the bodies of its inline modules removed."""
    out, i = [], 0
    for m in INLINE_MOD.finditer(code):
        if m.start() < i:
            continue
        out.append(code[i : m.end()])
        i = closing_brace(code, m.end() - 1)
    out.append(code[i:])
    return "".join(out)


def circles(edges):
    """The strongly connected components with more than one file (Tarjan)."""
    graph = {}
    for a, b in edges:
        graph.setdefault(a, set()).add(b)
        graph.setdefault(b, set())
    index, low, stack, on_stack, result, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                result.append(sorted(component))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return result


def main(roots):
    total_files, total_edges, failures = 0, 0, []
    for root in roots:
        crate = Crate(root)
        edges = crate.edges()
        total_files += len(crate.modules)
        total_edges += len(edges)
        for component in circles(edges):
            members = set(component)
            lines = [f"circle of {len(component)} files in {root}:"]
            for (a, b), names in sorted(edges.items()):
                if a in members and b in members:
                    lines.append(f"  {a} -> {b}: {', '.join(sorted(names))}")
            failures.append("\n".join(lines))
    if failures:
        print("\n".join(failures))
        print("import circles: move what both files need into a file of its own, or give the item one home")
        return 1
    print(f"imports: {total_files} files, {total_edges} dependencies between them, no circles")
    return 0


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    os.chdir(os.path.dirname(here))
    sys.exit(main(sys.argv[1:] or ["core/src", "wasm/src"]))
