#!/usr/bin/env python3
"""The configuration keys as the loaders read them: for each loader function in src/config/*.cpp,
every key it allows (expect_keys) and every read of a key (number, number_or, integer, boolean,
string, choice, numbers, matrix, path) with its arguments as the source writes them (the range
and unit, the default of number_or). A number_or default that names a field of the struct being
filled (`c.ramp_time`) is followed to the loader's assignment of that field before the read, or
else to the field's initializer in the headers. Markdown on
stdout; docs/configuration.md carries it between the markers, and
test/docs/docs_names_exist.sh fails when the two differ.
usage: config_keys.py REPO            the table on stdout
       config_keys.py REPO --write   the table into docs/configuration.md, between its markers"""
import os
import re
import sys

READS = ("number_or", "number", "integer", "boolean", "string", "choice", "numbers", "matrix",
         "path")
CALL = re.compile(r"(\w+)\s*(?:->|\.)\s*(" + "|".join(READS) + r"|expect_keys|at|find)\s*(?:<[^>(]*>)?\s*\(")
FUNC = re.compile(r"^[A-Za-z][\w:<>, ]*?\b(\w+)\s*\(([^;{]*?)\)\s*(?:const\s*)?\{", re.M)
ASSIGN = re.compile(r"(?:const\s+)?(?:std::optional<Node>|Node)\s+(\w+)\s*=\s*\(?\*?(\w+)\)?\s*(?:->|\.)\s*(?:at|find)\(\s*\"(\w+)\"\s*\)")


def args_at(text, i):
    """The argument text of the call whose '(' is at text[i - 1], balanced."""
    depth, j = 1, i
    while j < len(text) and depth:
        c = text[j]
        if c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
        elif c == '"':
            j += 1
            while j < len(text) and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
        j += 1
    return text[i:j - 1]


def clean(s):
    s = re.sub(r"//[^\n]*", "", s)
    s = re.sub(r'"\s+"', "", s)          # adjacent string literals
    return re.sub(r"\s+", " ", s).strip()


def functions(text):
    """(name, body) of each top-level function that takes a Node."""
    out = []
    for m in FUNC.finditer(text):
        start = m.end()
        body = args_at(text, start)  # braces balance the same way
        out.append((m.group(1), body))
    return out


def struct_fields(repo):
    """{struct name: {field: initializer text}} of every header under include/ and hal/."""
    out = {}
    for top in ("include", "hal"):
        for root, _, files in os.walk(os.path.join(repo, top)):
            for f in files:
                if not f.endswith(".h"):
                    continue
                text = open(os.path.join(root, f)).read()
                for m in re.finditer(r"\b(?:struct|class)\s+(\w+)[^;{]*\{", text):
                    body = args_at(text, m.end())
                    fields = out.setdefault(m.group(1), {})
                    for fm in re.finditer(r"^\s*[\w:<>]+\s+(\w+)\s*(?:=\s*([^;]+)|\{([^}]*)\});",
                                          body, re.M):
                        fields.setdefault(fm.group(1), clean(fm.group(2) or fm.group(3) or ""))
    return out


def resolve_default(body, pos, rest, structs):
    """'c.ramp_time, Range...' -> 'c.ramp_time = 0.5, Range...' where c is a T& declared above."""
    m = re.match(r"(\w+)\.(\w+)\s*,", rest)
    if not m:
        return rest
    decl, start = None, 0
    for d in re.finditer(r"([\w:]+)\s*&\s*" + m.group(1) + r"\s*=", body[:pos]):
        decl, start = d.group(1).split("::")[-1], d.end()
    # The loader's own assignment before the read wins over the struct's initializer.
    value = None
    for a in re.finditer(r"\b" + m.group(1) + r"\." + m.group(2) + r"\s*=\s*([^;=][^;]*);",
                         body[start:pos]):
        value = clean(a.group(1))
    if value is None and decl:
        value = structs.get(decl, {}).get(m.group(2))
    if not value:
        return rest
    return f"{m.group(1)}.{m.group(2)} = {value}" + rest[m.end() - 1:]


BEGIN, END = "<!-- begin: tools/docs/config_keys.py -->", "<!-- end: tools/docs/config_keys.py -->"


def main():
    repo = sys.argv[1]
    if sys.argv[2:] == ["--write"]:
        import io
        from contextlib import redirect_stdout
        buf = io.StringIO()
        with redirect_stdout(buf):
            sys.argv = sys.argv[:2]
            main()
        page = os.path.join(repo, "docs", "configuration.md")
        text = open(page).read()
        head, rest = text.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        open(page, "w").write(head + BEGIN + "\n" + buf.getvalue() + END + tail)
        return
    structs = struct_fields(repo)
    src = os.path.join(repo, "src", "config")
    print("| loader | section | key | read as | range, unit, default (as the loader writes them) |")
    print("|---|---|---|---|---|")
    for name in sorted(os.listdir(src)):
        if not name.endswith(".cpp"):
            continue
        text = open(os.path.join(src, name)).read()
        for fn, body in functions(text):
            if "expect_keys" not in body:
                continue
            paths = {}
            for a in ASSIGN.finditer(body):
                var, parent, key = a.groups()
                base = paths.get(parent, "")
                paths[var] = (base + "." if base else "") + key
            rows, seen = [], set()
            # Local helpers such as `optional_int("key", fallback, lo, hi)`: a lambda whose first
            # argument is the key; its section is that of the expect_keys that allows the key.
            helpers = re.findall(r"\bauto\s+(\w+)\s*=\s*\[", body)
            helper_rows = []
            if helpers:
                for h in re.finditer(r"\b(" + "|".join(helpers) + r")\(\s*\"(\w+)\"\s*,", body):
                    arg = clean(args_at(body, h.start(0) + len(h.group(1)) + 1))
                    rest = re.sub(r'^"\w+"\s*,\s*', "", arg)
                    helper_rows.append((h.group(2), h.group(1), rest))
            for c in CALL.finditer(body):
                var, kind = c.group(1), c.group(2)
                if kind in ("at", "find"):
                    continue
                arg = clean(args_at(body, c.end()))
                section = paths.get(var, "")
                if kind == "expect_keys":
                    keys = re.findall(r'"(\w+)"', arg)
                    for k in keys:
                        rows.append((section, k, "allowed", ""))
                    continue
                km = re.match(r'"(\w+)"\s*,?\s*(.*)$', arg)
                if not km:
                    continue
                rest = km.group(2)
                if kind == "number_or":
                    rest = resolve_default(body, c.start(), rest, structs)
                rows.append((section, km.group(1), kind, rest))
            for key, kind, rest in helper_rows:
                sections = {s for s, k, kd, _ in rows if k == key and kd == "allowed"}
                if len(sections) == 1:
                    rows.append((sections.pop(), key, kind, rest))
            # One row per (section, key): a read replaces the bare 'allowed'.
            merged = {}
            order = []
            for section, key, kind, rest in rows:
                k = (section, key)
                if k not in merged:
                    order.append(k)
                    merged[k] = (kind, rest)
                elif merged[k][0] == "allowed" or (kind != "allowed" and not merged[k][1]):
                    merged[k] = (kind, rest)
            for k in order:
                kind, rest = merged[k]
                rest = rest.replace("|", "\\|")
                print(f"| `{name}` {fn} | {k[0] or '-'} | `{k[1]}` | {kind} | {rest} |")


if __name__ == "__main__":
    main()
