#!/usr/bin/env bash
# The README and docs/ name only what exists (issue 23):
#   - README.md has at most 200 lines;
#   - every `seactl COMMAND [SUBCOMMAND]` in their code (inline code and fenced blocks) is a
#     command the built binary lists in its usage (`seactl --help`);
#   - every repository path they name (config/, tools/, test/, report/, docs/, src/, hal/,
#     include/, apps/ ...; globs allowed; a path that goes on with a <placeholder>, such as
#     config/srpar/patients/<name>.yaml, up to its directory) exists;
#   - every relative markdown link and image resolves, a #anchor to a heading of its page;
#   - the key table of docs/configuration.md is what tools/docs/config_keys.py reads from the
#     loaders today (src/config/*.cpp), so that no key is added or renamed unnoticed.
# usage: docs_names_exist.sh REPO SEACTL
set -u
repo=$1 seactl=$2
usage=$("$seactl" --help 2>&1) || { echo "FAIL: '$seactl --help' exited $?"; exit 1; }
keys=$(python3 "$repo/tools/docs/config_keys.py" "$repo") ||
  { echo "FAIL: tools/docs/config_keys.py failed"; exit 1; }
USAGE=$usage KEYS=$keys python3 - "$repo" <<'PY'
import glob, os, re, sys

repo = sys.argv[1]
fails = []
pages = [os.path.join(repo, "README.md")] + sorted(glob.glob(os.path.join(repo, "docs", "*.md")))

# 1. The README's length.
n = len(open(pages[0]).read().splitlines())
if n > 200:
    fails.append(f"README.md has {n} lines (at most 200)")

# 2. The binary's commands, as its usage lists them: "seactl WORD [word]".
commands, subs = set(), {}
for m in re.finditer(r"^\s*seactl ([a-z][\w-]*)(?: ([a-z][\w-]*))?", os.environ["USAGE"], re.M):
    commands.add(m.group(1))
    if m.group(2):
        subs.setdefault(m.group(1), set()).add(m.group(2))
if not commands:
    fails.append("seactl --help lists no command")


def code_of(text):
    """The code of a page: fenced blocks line by line, and inline code spans."""
    out, fenced = [], False
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        if fenced:
            out.append(line)
        else:
            out += re.findall(r"`([^`]+)`", line)
    return out


def prose_of(text):
    """The page without its fenced blocks and inline code (for links)."""
    text = re.sub(r"^\s*```.*?^\s*```", "", text, flags=re.M | re.S)
    return re.sub(r"`[^`]*`", "", text)


def slug(heading):
    s = heading.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def anchors(path):
    text = re.sub(r"^\s*```.*?^\s*```", "", open(path).read(), flags=re.M | re.S)
    return {slug(re.sub(r"[`*]", "", m.group(1))) for m in re.finditer(r"^#+\s+(.*)$", text, re.M)}


ROOTS = "config|tools|test|report|docs|src|hal|include|apps"
PATH = re.compile(r"(?<![\w./~-])((?:" + ROOTS + r")/[\w./*+-]*)")
# "seactl setup: ..." is a message's prefix (a word and a colon), not a command.
CMD = re.compile(r"(?:^|[\s(;|&])(?:[\w./-]*/)?seactl\s+([a-z][\w-]*)(?![\w:-])(?:\s+(\S+))?")
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
ncmd = npath = nlink = 0
for page in pages:
    rel = os.path.relpath(page, repo)
    text = open(page).read()
    for code in code_of(text):
        for m in CMD.finditer(code):
            cmd, sub = m.group(1), m.group(2)
            ncmd += 1
            if cmd not in commands:
                fails.append(f"{rel}: 'seactl {cmd}' is no command of the binary "
                             f"(it lists {', '.join(sorted(commands))})")
            elif cmd in subs and sub and re.fullmatch(r"[a-z][\w-]*", sub) and sub not in subs[cmd]:
                fails.append(f"{rel}: 'seactl {cmd} {sub}' is no subcommand of the binary "
                             f"(it lists {', '.join(sorted(subs[cmd]))})")
    for m in PATH.finditer(text):
        p = m.group(1).rstrip(".,:;)")
        npath += 1
        if text[m.end():m.end() + 1] == "<":
            p = os.path.dirname(p) or p
        full = os.path.join(repo, p)
        if not (glob.glob(full) if "*" in p else os.path.exists(full)):
            fails.append(f"{rel}: names '{p}', which is not in the repository")
    for m in LINK.finditer(prose_of(text)):
        target = m.group(1)
        if re.match(r"[a-z]+:", target):
            continue
        nlink += 1
        file, _, anchor = target.partition("#")
        dest = os.path.normpath(os.path.join(os.path.dirname(page), file)) if file else page
        if not os.path.exists(dest):
            fails.append(f"{rel}: link '{target}' does not resolve")
        elif anchor and dest.endswith(".md") and anchor not in anchors(dest):
            fails.append(f"{rel}: link '{target}': no heading '#{anchor}' in "
                         f"{os.path.relpath(dest, repo)}")

# 3. The configuration reference's key table against the loaders.
conf = os.path.join(repo, "docs", "configuration.md")
begin, end = "<!-- begin: tools/docs/config_keys.py -->", "<!-- end: tools/docs/config_keys.py -->"
text = open(conf).read() if os.path.exists(conf) else ""
if begin not in text or end not in text:
    fails.append("docs/configuration.md has no key table between the config_keys.py markers")
else:
    table = text.split(begin, 1)[1].split(end, 1)[0].strip()
    want = os.environ["KEYS"].strip()
    if table != want:
        have_rows, want_rows = set(table.splitlines()), set(want.splitlines())
        for row in sorted(want_rows - have_rows)[:10]:
            fails.append(f"docs/configuration.md: the loader has, the page lacks: {row}")
        for row in sorted(have_rows - want_rows)[:10]:
            fails.append(f"docs/configuration.md: the page has, the loader lacks: {row}")
        fails.append("docs/configuration.md: key table stale; regenerate it with "
                     "python3 tools/docs/config_keys.py . --write")

for f in fails:
    print("FAIL:", f)
if fails:
    sys.exit(1)
print(f"ok: README {n} lines; {len(pages)} pages name {ncmd} seactl commands, {npath} paths and "
      f"{nlink} links, all of which exist; the key table matches the loaders")
PY
