"""Drift tests of the documentation: what a user reads must speak of the software only, document every option,
name only files that exist, and quote the defaults the code has.

These tests read the checkout only (RFCORR_SOURCE_DIR, else this file's ../..): they need neither a build nor
the rfcorr module, and take well under a second. Every failure names the file, the line and the offending text.

1. No development-process words in what a user reads (README.md, docs/, pipelines/, configs/, examples/, the
   string literals of stages/, common/ and python/bindings/*.cpp -- the --help texts, messages and the bindings'
   docstrings -- and the docstrings of python/rfcorr/).
2. Every key of configs/default.json is documented in README.md or docs/, and every pipeline key in
   pipelines/README.md.
3. Every mention of a repository file or folder (in the docs and in code comments) names one that exists.
4. Every default the docs quote for an option is the one configs/default.json holds.

The C++ side has its own drift checks (tests/stage/test_drift.cpp: the registry against the mains, and the
relative *links* of README.md and docs/*.md; tests/api/test_sections.cpp: configs/default.json against the
declarations).
"""
import ast
import bisect
import fnmatch
import io
import json
import os
import re
import subprocess
import tokenize
from pathlib import Path

ROOT = Path(os.environ.get("RFCORR_SOURCE_DIR") or Path(__file__).resolve().parent.parent.parent).resolve()


# ----------------------------------------------------------------------------------------------------------
# Reading the checkout


def rel(path):
    return Path(path).resolve().relative_to(ROOT).as_posix()


def read(path):
    return Path(path).read_text(encoding="utf-8", errors="replace")


def line_of(text, offset):
    """The 1-based line of a character offset."""
    return text.count("\n", 0, offset) + 1


def where(path, text, offset):
    return f"{rel(path)}:{line_of(text, offset)}"


def snippet(text, start, end, around=40):
    """The offending text with a little context, on one line."""
    s = text[max(0, start - around):min(len(text), end + around)]
    return " ".join(s.split())


def _tracked():
    """The repository's files: tracked and not ignored (git ls-files), or, outside a git checkout, every file
    below the root except build/ and dot folders."""
    try:
        out = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-co", "--exclude-standard", "-z"],
                             capture_output=True, check=True, timeout=20).stdout.decode()
        files = {f for f in out.split("\0") if f}
        if files:
            return {f for f in files if (ROOT / f).exists()}
    except (OSError, subprocess.SubprocessError):
        pass
    files = set()
    for dirpath, dirnames, filenames in os.walk(ROOT):
        dirnames[:] = [d for d in dirnames if not d.startswith(".") and not (Path(dirpath) == ROOT and d.startswith("build"))]
        for f in filenames:
            files.add(rel(Path(dirpath) / f))
    return files


FILES = _tracked()
FOLDERS = {str(p) for f in FILES for p in Path(f).parents if str(p) != "."}


def files_under(folder, suffixes=None):
    """The repository's files below `folder` (a path relative to the root; '' for all), sorted, optionally only
    those whose name ends in one of `suffixes`."""
    prefix = folder.rstrip("/") + "/" if folder else ""
    return [ROOT / f for f in sorted(FILES) if f.startswith(prefix) and (suffixes is None or f.endswith(tuple(suffixes)))]


def doc_pages():
    """README.md and every Markdown page of docs/ (subfolders included)."""
    return [ROOT / "README.md"] + files_under("docs", [".md"])


# ----------------------------------------------------------------------------------------------------------
# Markdown: code, blocks and headings

FENCE = re.compile(r"^[ \t]*(```|~~~)[^\n]*\n.*?^[ \t]*\1[ \t]*$", re.M | re.S)
CODE_SPAN = re.compile(r"`[^`\n]+(?:\n[^`\n]+)*?`")  # a span may continue on the next line, not across a blank one


def code_ranges(text):
    """The (start, end) offsets of fenced code blocks and code spans of a Markdown text, sorted."""
    ranges = [m.span() for m in FENCE.finditer(text)]
    blanked = list(text)
    for a, b in ranges:
        blanked[a:b] = " " * (b - a)
    ranges += [m.span() for m in CODE_SPAN.finditer("".join(blanked))]
    return sorted(ranges)


def in_ranges(ranges, offset):
    i = bisect.bisect_right(ranges, (offset, float("inf"))) - 1
    return i >= 0 and ranges[i][0] <= offset < ranges[i][1]


class Block:
    """A Markdown section: from a heading to the next heading of any level (the leaf), with the heading lines
    of the sections it lies in (its ancestors). The text before the first heading is a block of level 0."""

    def __init__(self, level, start, end, heading, ancestors):
        self.level, self.start, self.end, self.heading, self.ancestors = level, start, end, heading, ancestors

    def scope(self, text):
        """What names the config sections of this block: its own text and its ancestors' headings."""
        return "\n".join(self.ancestors + [text[self.start:self.end]])


def blocks(text):
    """The Blocks of a Markdown text, in order (headings inside fenced code are not headings)."""
    fences = [m.span() for m in FENCE.finditer(text)]
    heads = [(len(m.group(1)), m.start(), m.group(0)) for m in re.finditer(r"^(#{1,6})[ \t]+[^\n]*", text, re.M)
             if not in_ranges(fences, m.start())]
    out, stack = [], []  # stack: (level, heading line)
    starts = [(0, 0, "")] + heads
    for i, (level, start, heading) in enumerate(starts):
        end = starts[i + 1][1] if i + 1 < len(starts) else len(text)
        while stack and stack[-1][0] >= level:
            stack.pop()
        out.append(Block(level, start, end, heading, [h for _, h in stack]))
        if level:
            stack.append((level, heading))
    return out


def block_at(bl, offset):
    for b in bl:
        if b.start <= offset < b.end:
            return b
    return bl[-1]


# ----------------------------------------------------------------------------------------------------------
# C++ and Python: string literals and comments


def cpp_tokens(text):
    """The comments and string literals of a C++ source, as (kind, start, end, value, where) with kind 'comment'
    or 'string' and `where` the source offset of every character of the value. Adjacent string literals
    ("a" "b", across lines) are one string, as the compiler joins them; escapes are decoded far enough for the
    words to be words (\\n is a newline). Raw strings, character literals and digit separators (1'000) are
    understood; the preprocessor is not (an #include "x.hpp" is a string)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(("comment", i, j, text[i + 2:j], range(i + 2, j)))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j
            out.append(("comment", i, j + 2, text[i + 2:j], range(i + 2, j)))
            i = j + 2
        elif c.isalpha() or c == "_":
            j = i
            while j < n and (text[j].isalnum() or text[j] == "_"):
                j += 1
            word = text[i:j]
            if word in ("R", "u8R", "uR", "UR", "LR") and j < n and text[j] == '"':
                k = text.find("(", j)
                delim = text[j + 1:k]
                close = text.find(")" + delim + '"', k)
                close = n if close < 0 else close
                out.append(("string", i, close + len(delim) + 2, text[k + 1:close], list(range(k + 1, close))))
                i = close + len(delim) + 2
            else:
                i = j
        elif c.isdigit():
            j = i + 1
            while j < n and (text[j].isalnum() or text[j] in "_.'" or (text[j] in "+-" and text[j - 1] in "eEpP")):
                j += 1
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            if c == '"':
                value, offsets, k = [], [], i + 1
                while k < j:
                    if text[k] == "\\" and k + 1 < j:
                        value.append({"n": "\n", "t": "\t"}.get(text[k + 1], text[k + 1]))
                        offsets.append(k)
                        k += 2
                    else:
                        value.append(text[k])
                        offsets.append(k)
                        k += 1
                out.append(("string", i, j + 1, "".join(value), offsets))
            i = j + 1
        else:
            i += 1
    joined = []
    for tok in out:
        if (tok[0] == "string" and joined and joined[-1][0] == "string" and not text[joined[-1][2]:tok[1]].strip()):
            kind, start, _, value, offsets = joined[-1]
            joined[-1] = (kind, start, tok[2], value + tok[3], list(offsets) + list(tok[4]))
        else:
            joined.append(tok)
    return joined


def test_the_cpp_reader():
    """Comments and strings apart, adjacent literals joined, raw strings, character literals ('"'), digit
    separators (1'000), escapes; and every character of a string placed on its source line."""
    source = ('int a = 1\'000; char q = \'"\';  // a "comment"\n'
              'auto s = "one\\n"\n    "two \\"q\\"";\nauto r = R"x(raw "text")x"; /* block */\n')
    toks = cpp_tokens(source)
    assert [(k, v) for k, _, _, v, _ in toks] == [("comment", ' a "comment"'), ("string", 'one\ntwo "q"'),
                                                  ("string", 'raw "text"'), ("comment", " block ")]
    text, offsets = toks[1][3], toks[1][4]
    assert place_in(Path(ROOT / "x.cpp"), text, (source, offsets), text.index("q")) == "x.cpp:3"


def python_docstrings(path):
    """(line, docstring) of the module, its classes and its functions."""
    tree = ast.parse(read(path), str(path))
    out = []
    for node in [tree] + [n for n in ast.walk(tree) if isinstance(n, (ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))]:
        body = getattr(node, "body", [])
        if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant) \
                and isinstance(body[0].value.value, str):
            out.append((body[0].lineno, body[0].value.value))
    return out


def python_comments(path):
    """(line, text) of the comments and docstrings of a Python file."""
    text = read(path)
    out = []
    try:
        for tok in tokenize.generate_tokens(io.StringIO(text).readline):
            if tok.type == tokenize.COMMENT:
                out.append((tok.start[0], tok.string[1:]))
        out += python_docstrings(path)
    except (SyntaxError, tokenize.TokenError):
        out = hash_comments(text)
    return out


def hash_comments(text):
    """(line, text) of the '#' comments of a shell script, a CMake file or a Makefile (from a '#' at the start
    of a line or after a blank; quotes are not understood)."""
    out = []
    for number, line in enumerate(text.splitlines(), 1):
        m = re.search(r"(?:^|\s)#(?!!)(.*)", line)
        if m:
            out.append((number, m.group(1)))
    return out


# ----------------------------------------------------------------------------------------------------------
# 1. No development-process words in what a user reads

# A commit hash: 7-40 hex digits with at least one digit and one letter a-f, standing alone (not inside a word,
# a longer hex string, a hex colour #a1b2c3d4 or a 0x literal). "decade", "facade" have no digit; 1e10 is short.
COMMIT_HASH = r"(?<![\w#-])(?=[0-9a-f]{0,39}[0-9])(?=[0-9a-f]{0,39}[a-f])[0-9a-f]{7,40}(?![\w-])"

# Roots that only exist on some machine. /tmp/ is the exception: /tmp/NAME is how an example command names a
# scratch folder, so it is accepted in Markdown code (blocks and spans) and in examples/, and refused
# elsewhere (running prose, JSON strings, help texts, docstrings), where it would be a place on one machine.
MACHINE_PATH = r"(?<![\w.~$}/-])/(?:work|home|root|Users|mnt|media|scratch)/[^\s`'\")]*"
TMP_PATH = r"(?<![\w.~$}/-])/tmp/[^\s`'\")]*"

PROCESS_WORDS = [
    ("an issue of the tracker ('issue 13', 'this issue', 'the orientation issue's')", re.compile(r"\bissues?\b", re.I)),
    # "#13" after a blank, a bracket or the start; not "&#13;", an anchor (page.md#4) or a colour (color:#222).
    ("an issue number", re.compile(r"(?:^|(?<=[\s(\[]))(?<!:\s)#\d{1,6}\b(?![;}])")),
    ("a pull or merge request", re.compile(r"\bPRs?\b|\b(?:pull|merge) requests?\b", re.I)),
    ("a commit hash", re.compile(COMMIT_HASH)),
    ("commits, branches or worktrees of the repository",
     re.compile(r"\bcommits\b|\bworktrees?\b|\bbranch(?:es)?\b(?! of\b)|\bmain's\b|\bmain of \d{4}-\d\d-\d\d\b", re.I)),
    ("the machine something was done on ('this machine', 'the project's VM'; say 'a 2-core machine')",
     re.compile(r"\b(?:this|our|the project's)\s+(?:\d+-core\s+)?(?:VM|machine|box|host|computer|laptop|server)s?\b"
                r"|\bVMs?\b", re.I)),
    ("the people working on the project", re.compile(r"\bengineers?'?s?\b|\bmaintainers?'?s?\b|\breviewers?'?s?\b", re.I)),
    ("the time of writing", re.compile(r"\bwhen\s+this\s+was\s+written\b|\b(?:at|as\s+of)\s+the\s+time\s+of\s+writing\b"
                                       r"|\bas\s+of\s+(?:this\s+)?writing\b", re.I)),
    ("a note to editors (an HTML comment)", re.compile(r"<!--")),
    ("a to-do marker", re.compile(r"\b(?:TODO|FIXME|XXX)\b")),
    ("a machine-specific absolute path", re.compile(MACHINE_PATH)),
]


def process_word_hits(text, allow_tmp=lambda offset: False):
    """(start, end, what) of every development-process word of a text."""
    hits = [(m.start(), m.end(), what) for what, rx in PROCESS_WORDS for m in rx.finditer(text)]
    hits += [(m.start(), m.end(), "a scratch path outside an example command (/tmp/ belongs in code)")
             for m in re.finditer(TMP_PATH, text) if not allow_tmp(m.start())]
    return sorted(hits)


def user_texts():
    """Every user-facing text as (path, text, origin for place_in, allow_tmp): the Markdown pages, the
    pipelines, the configs, the examples, the C++ string literals (help texts, messages), the Python
    docstrings. C++ comments are not user-facing and are not read here."""
    out = []
    for page in doc_pages() + [ROOT / "pipelines" / "README.md"]:
        text = read(page)
        ranges = code_ranges(text)
        out.append((page, text, None, lambda o, r=ranges: in_ranges(r, o)))
    for path in files_under("pipelines", [".json"]) + files_under("configs"):
        out.append((path, read(path), None, lambda o: False))
    for path in files_under("examples"):
        out.append((path, read(path), None, lambda o: True))
    for path in (files_under("stages", [".cpp", ".hpp"]) + files_under("common", [".cpp", ".hpp", ".h"])
                 + files_under("python", [".cpp"])):
        text = read(path)
        for kind, start, end, value, offsets in cpp_tokens(text):
            if kind == "string":
                out.append((path, value, (text, offsets), lambda o: False))
    for path in files_under("python/rfcorr", [".py"]):
        for line, doc in python_docstrings(path):
            out.append((path, doc, line, lambda o: False))
    return out


def place_in(path, text, origin, offset):
    """file:line of an offset into a text of user_texts: the file itself (origin None), a docstring that starts on
    line `origin`, or a C++ string whose characters come from (source, offsets)."""
    if origin is None:
        return where(path, text, offset)
    if isinstance(origin, int):
        return f"{rel(path)}:{origin + text.count(chr(10), 0, offset)}"
    source, offsets = origin
    return where(path, source, offsets[min(offset, len(offsets) - 1)] if offsets else 0)


def test_no_development_process_words_in_what_a_user_reads():
    """README.md, docs/, pipelines/ (README and every JSON string: descriptions and reports go into the users'
    summaries, and the files are the experiments' documentation), configs/, examples/, the string literals of
    stages/, common/ and python/bindings/*.cpp (the --help texts, the messages, the bindings' docstrings), and the
    docstrings of python/rfcorr/ speak of the software only: no issue numbers or tracker references, commit
    hashes, branches, absolute paths of one machine (/work/, /home/, /root/...; /tmp/NAME only inside Markdown
    code or an example, as a scratch folder to type), 'this machine' or 'this VM' (where something was measured
    is 'a 2-core machine'), 'when this was written', the people who wrote it, HTML comments addressed to
    editors, TODO/FIXME/XXX."""
    problems = []
    for path, text, origin, allow_tmp in user_texts():
        for start, end, what in process_word_hits(text, allow_tmp):
            problems.append(f"{place_in(path, text, origin, start)}: {what}: {text[start:end]!r} in "
                            f"\"{snippet(text, start, end)}\"")
    assert not problems, "development-process words in user-facing text:\n" + "\n".join(problems)


def test_the_process_word_patterns_find_what_they_should_and_nothing_else():
    """The patterns themselves, so that a broken one cannot pass the test above by finding nothing."""
    bad = ["see issue 13", "fixed in #13.", "(the orientation issue's)", "as of 3f259c1,", "commit 0cdafc7e15a0",
           "on this machine", "on this 2-core machine", "the project's 2-core VM", "other engineers' jobs",
           "Not run yet when this was written", "<!-- figures: updated -->", "TODO: more", "in /work/main/build",
           "at /home/me/data", "one branch.", "main's figures", "main of 2026-12-16", "clean worktrees",
           "the runs in /tmp/run3"]
    for text in bad:
        assert process_word_hits(text), f"not found: {text!r}"
    good = ["a 2-core machine shared with other jobs", "the decade", "#ff8800 and #a1b2c3d4", "0x1f2e3d4c5b",
            "a sha256 of 9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08",
            "1e-10 and 2.5e+07", "## 3. The score", "[demo](results.md#demo)", "a partial commit of outputs",
            "a branch of the tree", "`rfcorr-match --work /tmp/w`", "the machines", "tr_reg_080", "XXXL",
            "background:#fff;color:#222}", "/usr/bin/python3 and $HOME/work/x"]
    for text in good:
        allow = (lambda o: True) if "`" in text else (lambda o: False)
        assert not process_word_hits(text, allow), f"found in {text!r}: {process_word_hits(text, allow)}"


# ----------------------------------------------------------------------------------------------------------
# 2. Every option documented


def defaults():
    return json.loads(read(ROOT / "configs" / "default.json"))


def config_sections(cfg=None):
    """{section: {key: default}} of configs/default.json, without its comments."""
    cfg = defaults() if cfg is None else cfg
    return {s: {k: v for k, v in keys.items() if not k.startswith("_")} for s, keys in cfg.items()
            if not s.startswith("_") and isinstance(keys, dict)}


def full_key(section, key):
    return re.compile(r"(?<![\w.-])" + re.escape(section) + r"\." + re.escape(key) + r"(?![\w])")


LISTED = r"((?:`\w+`\s*(?:,|and|/)?\s*)+)"


def sections_named(scope, cfg):
    """The config sections a piece of Markdown names: 'section `fmap`', '`fmap` and `refine` sections',
    'sections `a`, `b`', or `fmap.some_key` for a key that section has."""
    named = set()
    for m in re.finditer(r"\bsections?\s+" + LISTED + r"|" + LISTED + r"\s*sections?\b", scope):
        named |= set(re.findall(r"`(\w+)`", m.group(0)))
    for m in re.finditer(r"(?<![\w.-])([a-z]+)\.([a-z_0-9]+)", scope):
        if m.group(1) in cfg and m.group(2) in cfg[m.group(1)]:
            named.add(m.group(1))
    return {s for s in named if s in cfg}


def backticked_keys(text):
    """The option names in code spans of a text: `key` or `key = value`."""
    return set(re.findall(r"`([a-z][a-z0-9_]*)(?:\s*=[^`]*)?`", text))


def documented_in(text, cfg):
    """{(section, key): offset} of the options one Markdown page documents: `section.key` anywhere, or `key` in a
    code span of a part of the page (heading to next heading) that names the config section ('section
    `gtmatch`', '`fmap` and `refine` sections', or another `gtmatch.key`), the headings of the parts it lies in
    included (so a '### ...' under '## ZoomOut (section `refine`)' names `refine`)."""
    found = {}
    for s, keys in cfg.items():
        for k in keys:
            m = full_key(s, k).search(text)
            if m:
                found[(s, k)] = m.start()
    for b in blocks(text):
        named = sections_named(b.scope(text), cfg)
        for key in backticked_keys(text[b.start:b.end]):
            for s in named:
                if key in cfg[s]:
                    found.setdefault((s, key), b.start)
    return found


def test_every_config_key_is_documented():
    """Every section and key of configs/default.json is described in README.md or docs/ (the rule of
    documented_in: `section.key`, or `key` in a part of a page that names the config section), so that nothing
    a user can --set is known only to the code."""
    cfg = config_sections()
    found = {}
    for page in doc_pages():
        for key in documented_in(read(page), cfg):
            found.setdefault(key, page)
    path = ROOT / "configs" / "default.json"
    text = read(path)

    def place(s, k=None):
        m = re.search(r'"' + re.escape(s) + r'"\s*:\s*\{', text)
        start = m.end() if m else 0
        if k is not None:
            m = re.compile(r'"' + re.escape(k) + r'"\s*:').search(text, start)
        return where(path, text, m.start() if m else start)

    missing = [f"{place(s, k)}: {s}.{k} (default {json.dumps(v)})" for s, keys in cfg.items()
               for k, v in keys.items() if (s, k) not in found]
    assert not missing, ("options not documented in README.md or docs/ (write `section.key`, or `key` in a part "
                         "of a page that names the section):\n" + "\n".join(missing))
    docs = "\n".join(read(p) for p in doc_pages())
    unnamed = [f"{place(s)}: {s}" for s in cfg if not re.search(r"`" + s + r"`|(?<![\w.-])" + s + r"\.[a-z]", docs)]
    assert not unnamed, "config sections never named in README.md or docs/:\n" + "\n".join(unnamed)


def test_the_documented_option_rule():
    """The rule itself, on a made-up page: a full name, a key in a part that names its section (in the heading of
    a part it lies in, or as 'the `x` and `y` sections'), and not a key in a part that names another section."""
    cfg = {"gtmatch": {"rounds": 3, "extend": True, "seed": 1}, "fmap": {"seed": 2, "nearest": "auto"},
           "refine": {"seed": 3, "nearest": "auto"}}
    page = ("# Page\n\n`gtmatch.extend` adds.\n\n## Matches (section `gtmatch`)\n\n### Rounds\n\n`rounds` (3).\n\n"
            "## Maps\n\nThe keys of the `fmap` and `refine` sections: `nearest`.\n\n## Other\n\n`seed` (1).\n")
    assert set(documented_in(page, cfg)) == {("gtmatch", "extend"), ("gtmatch", "rounds"), ("fmap", "nearest"),
                                             ("refine", "nearest")}


def schema_keys():
    """The keys rfcorr-plan accepts, from common/pipeline/validate.cpp: {array name: {key: 'file:line'}}."""
    path = ROOT / "common" / "pipeline" / "validate.cpp"
    source = read(path)
    out = {}
    for m in re.finditer(r"const Key (k\w+Keys)\[\] = \{(.*?)\};", source, re.S):
        out[m.group(1)] = {k.group(1): where(path, source, m.start(2) + k.start())
                           for k in re.finditer(r'\{"(\w+)",\s*Kind::', m.group(2))}
    return out


def pipeline_keys_used():
    """{key: 'file:line (where)'} of every key the pipelines use (top level, runs, exports, correspondence
    objects); keys starting with '_' are comments."""
    used = {}

    def note(path, text, key, what):
        if key.startswith("_") or key in used:
            return
        m = re.search(r'"' + re.escape(key) + r'"\s*:', text)
        used[key] = f"{where(path, text, m.start() if m else 0)} ({what})"

    for path in files_under("pipelines", [".json"]):
        text = read(path)
        p = json.loads(text)
        for key in p:
            note(path, text, key, "top level")
        for run in p.get("runs", []):
            for key in run:
                note(path, text, key, "a run")
        for e in p.get("export", []):
            for key in e:
                note(path, text, key, "an export")
        if isinstance(p.get("correspondence"), dict):
            for key in p["correspondence"]:
                note(path, text, key, "the correspondence")
    return used


def pipeline_keys_documented(text):
    """The keys a pipelines/README.md text documents: `key` in a code span, or "key" inside one
    (`[{"id", "train", ...}]`)."""
    keys = set()
    for span in CODE_SPAN.finditer(text):
        s = span.group(0)[1:-1]
        keys |= set(re.findall(r'"(\w+)"', s))
        if re.fullmatch(r"[a-z_]+", s):
            keys.add(s)
    return keys


def test_every_pipeline_key_is_documented():
    """Every key the pipelines use, and every key rfcorr-plan accepts (common/pipeline/validate.cpp's tables), is
    explained in pipelines/README.md, in a code span (`key`, or "key" in a listing such as
    `[{"id", "train", ...}]`)."""
    documented = pipeline_keys_documented(read(ROOT / "pipelines" / "README.md"))
    assert pipeline_keys_documented('| `name` | x |\n`[{"id", "train"}]` and `a b`') == {"name", "id", "train"}
    used = pipeline_keys_used()
    schema = schema_keys()
    assert set(schema) >= {"kPipelineKeys", "kRunKeys", "kExportKeys", "kCorrespondenceKeys"} and \
        len(schema["kPipelineKeys"]) > 10, f"common/pipeline/validate.cpp: the key tables were not found: {schema}"
    missing = [f"{place}: '{key}'" for key, place in sorted(used.items()) if key not in documented]
    missing += [f"{place} ({array}): '{key}'" for array, keys in sorted(schema.items())
                for key, place in keys.items() if key not in documented]
    assert not missing, "pipeline keys not documented in pipelines/README.md:\n" + "\n".join(sorted(set(missing)))


# ----------------------------------------------------------------------------------------------------------
# 3. Every reference resolves

TOP = ("docs", "bench", "common", "stages", "tests", "pipelines", "configs", "scripts", "examples", "experiments",
       "python", "fuzz", "data")
MENTION = re.compile(r"(?<![\w./$~-])((?:" + "|".join(TOP) + r")/[\w./{}*<>,-]*)")
# A source file named from its module folder (`spectral/laplacian.hpp`, `fmap/orientation.{hpp,cpp}`): it lies in
# common/ or beside the file that names it (fuzz/README.md names its two harnesses so).
MODULES = sorted(p.name for p in (ROOT / "common").iterdir() if p.is_dir()) if (ROOT / "common").is_dir() else []
MODULE_MENTION = re.compile(r"(?<![\w./$~-])((?:" + "|".join(MODULES) + r")/[\w.-]+\.(?:hpp|cpp|h|\{\w+(?:,\w+)+\}))(?![\w])")
# Capitalised names of files that are not placeholders.
FILE_WORDS = {"README", "LICENSE", "CMakeLists", "Makefile", "Snakefile"}


def is_placeholder(path):
    """A templated name: a component in braces without a comma ({name}), in angle brackets (<test>), a word in
    capitals (NAME, OUT, DATA, ID) other than README and its kind, or a single letter (`common/x/`)."""
    for part in path.split("/"):
        if re.search(r"\{[^,}]*\}|<|>", part) or re.fullmatch(r"[a-z]", part):
            return True
        if any(re.fullmatch(r"[A-Z][A-Z0-9]+", w) and w not in FILE_WORDS for w in re.split(r"[._-]", part)):
            return True
    return False


def expand(path):
    """common/mesh/orient.{hpp,cpp} -> both files."""
    m = re.search(r"\{([^{}]*,[^{}]*)\}", path)
    if not m:
        return [path]
    return [x for alt in m.group(1).split(",") for x in expand(path[:m.start()] + alt.strip() + path[m.end():])]


def generated_folders():
    """The folders .gitignore anchors at the root (/build*/, /results/, /bench/out/): made by builds and runs, so a
    path below one names an output, not a file of the repository."""
    path = ROOT / ".gitignore"
    lines = read(path).splitlines() if path.exists() else []
    return [l.strip().strip("/") for l in lines if l.strip().startswith("/") and l.strip().endswith("/")]


GENERATED = generated_folders()


def is_generated(path):
    parts = path.split("/")
    return any(fnmatch.fnmatchcase("/".join(parts[:g.count("/") + 1]), g) for g in GENERATED)


def exists(path):
    path = path.rstrip("/")
    if "*" in path:
        rx = re.compile("^" + re.escape(path).replace(r"\*", "[^/]*") + "(/|$)")
        return any(rx.match(f) for f in FILES)
    return path in FILES or path in FOLDERS


def mentions(text):
    """(offset, path, folders it may be relative to) of the repository paths a text mentions, without trailing
    punctuation, placeholders and generated folders. A path from the root has the folder ''; a module-relative
    one (`spectral/laplacian.hpp`) has 'common' and '.' (the mentioning file's folder)."""
    out = []
    for m in MENTION.finditer(text):
        path = re.sub(r"[.,:]+$", "", m.group(1))
        path = re.sub(r",[^{}]*$", "", path) if "{" not in path else path
        if path.count("/") == 0 or is_placeholder(path) or path.endswith("/...") or is_generated(path):
            continue
        out.append((m.start(1), path, ("",)))
    for m in MODULE_MENTION.finditer(text):
        out.append((m.start(1), m.group(1), ("common", ".")))
    return out


def reference_texts():
    """(path, line, text) of every place a file may be mentioned: the Markdown pages (README.md, docs/ and the
    READMEs of every folder, whole), and the comments of the code (C++ comments, Python comments and
    docstrings, '#' comments of shell, CMake and Make files) in common/, stages/, python/, tests/,
    experiments/, bench/, scripts/, fuzz/ and the top-level build files."""
    out = []
    for path in files_under("", [".md"]):
        if not rel(path).startswith(("build/", ".")):
            out.append((path, 1, read(path)))
    folders = ["common", "stages", "python", "tests", "experiments", "bench", "scripts", "fuzz"]
    code = [p for f in folders for p in files_under(f)] + [ROOT / "CMakeLists.txt", ROOT / "Makefile.experiments"]
    for path in code:
        if not path.is_file():
            continue
        name = path.name
        if name.endswith((".cpp", ".hpp", ".h", ".cc")):
            text = read(path)
            for kind, start, end, value, _ in cpp_tokens(text):
                if kind == "comment":
                    out.append((path, line_of(text, start), value))
        elif name.endswith(".py"):
            for line, value in python_comments(path):
                out.append((path, line, value))
        elif name.endswith((".sh", ".cmake", ".mk", ".yaml", ".yml")) or name in ("CMakeLists.txt",) \
                or name.startswith("Makefile") or ("." not in name and read(path).startswith("#!")):
            for line, value in hash_comments(read(path)):
                out.append((path, line, value))
    return out


def test_every_mentioned_file_exists():
    """Every mention of a repository file or folder (docs/NAME.md, bench/spectrum/README.md, common/mesh/read.hpp,
    tests/e2e/golden, pipelines/demo.json, configs/..., scripts/..., examples/..., or a module's
    `spectral/laplacian.hpp`) in the Markdown pages and in the code's comments names one that exists. Templated
    names are skipped (pipelines/NAME.json, {name}, <test>, a single-letter folder), as are the folders
    .gitignore anchors at the root (build/, results/, work/, bench/out/: outputs) and paths that start
    elsewhere (OUT/..., DATA/...). `a.{hpp,cpp}` stands for both files; a * must match something. Relative
    Markdown links are tests/stage/test_drift.cpp's ("every relative link")."""
    problems = []
    for path, line0, text in reference_texts():
        here = Path(rel(path)).parent.as_posix()
        for offset, mentioned, bases in mentions(text):
            for p in expand(mentioned):
                candidates = [p if b == "" else f"{here if b == '.' else b}/{p}" for b in bases]
                if not any(exists(c.lstrip("./")) for c in candidates):
                    problems.append(f"{rel(path)}:{line0 + text.count(chr(10), 0, offset)}: '{p}' does not exist "
                                    f"(in \"{snippet(text, offset, offset + len(mentioned))}\")")
    assert not problems, "mentions of files that are not in the repository:\n" + "\n".join(problems)


def test_the_mention_pattern_finds_paths_and_skips_placeholders():
    """The patterns themselves: what counts as a mention, what is a placeholder, how {a,b} and * resolve."""
    found = [p for _, p, _ in mentions("see docs/spectrum.md, `common/mesh/orient.{hpp,cpp}` and pipelines/NAME.json; "
                                       "OUT/NAME/plan.mk, build/bin, corres/{name}.vts, common/x/, bench/out/geodesic, "
                                       "bench/forest/. and `spectral/laplacian.hpp`")]
    assert found == ["docs/spectrum.md", "common/mesh/orient.{hpp,cpp}", "bench/forest/", "spectral/laplacian.hpp"]
    assert expand("common/mesh/orient.{hpp,cpp}") == ["common/mesh/orient.hpp", "common/mesh/orient.cpp"]
    assert exists("docs/stages.md") and exists("tests/e2e/golden") and exists("pipelines/*.json")
    assert not exists("docs/symmetry-nowhere.md") and not exists("pipelines/*.yaml")
    assert len(reference_texts()) > 1000  # the comments are read (a broken reader would find none)


# ----------------------------------------------------------------------------------------------------------
# 4. The defaults the docs quote

NUMBER = r"-?(?:\d{1,3}(?:,\d{3})+|\d+)(?:\.\d+)?(?:e[-+]?\d+)?(?![\w]|\.\d)"  # 8,000 is a number; 5, 9 a list
WORD = r"[a-z][\w-]*"
VALUE = r"`?[\[{]?(" + NUMBER + r"(?:,\s+" + NUMBER + r")*|" + WORD + r")[\]}]?`?"
# Words after "default" that begin a description rather than name a value ("default the map's file name").
NOT_VALUES = {"the", "a", "an", "is", "as", "from"}
FULL = r"`([a-z]+)\.([a-z_0-9]+)"
KEY = r"(?<![\w.])`([a-z][a-z_0-9]*)"
# (pattern, whether it names the section): the value is the last group.
DEFAULT_FORMS = [
    (FULL + r"`\)?\s*[,(]\s*(?:the\s+)?default:?\s+" + VALUE, True),    # `s.k` (default X), `s.k`, default X
    (FULL + r"`\s*\((" + NUMBER + r")[),;]", True),                    # `s.k` (0.05)
    (FULL + r"`\s*=\s*" + VALUE, True),                                # `s.k` = X
    (FULL + r"\s*=\s*([^`]+)`,?\s*\(?(?:the\s+)?default\b", True),     # `s.k = X` (the default)
    (KEY + r"`\)?\s*[,(]\s*(?:the\s+)?default:?\s+" + VALUE, False),
    (KEY + r"`\s*\((" + NUMBER + r")[),;]", False),
    (KEY + r"`\s*=\s*" + VALUE, False),
]


def parse_value(text):
    text = text.strip("`[]{} \n")
    if re.fullmatch(NUMBER + r"(?:,\s+" + NUMBER + r")+", text):
        return [float(x.replace(",", "")) for x in re.split(r",\s+", text)]
    if re.fullmatch(NUMBER, text):
        return float(text.replace(",", ""))
    return {"on": True, "off": False, "true": True, "false": False}.get(text, text)


def agrees(quoted, default):
    if isinstance(default, bool):
        return quoted is default
    if isinstance(default, (int, float)):
        return isinstance(quoted, float) and abs(quoted - default) <= 1e-12 * max(1.0, abs(default))
    if isinstance(default, list):
        if isinstance(quoted, float):
            quoted = [quoted]
        return isinstance(quoted, list) and len(quoted) == len(default) and all(agrees(q, d) for q, d in zip(quoted, default))
    return quoted == default


def quoted_defaults_in(text, cfg):
    """(offset, section, key, quoted text, value) of every default a Markdown page states in one of these forms
    (the key in a code span; any whitespace between the words):
      `section.key` (default X) / `section.key`, default X / `section.key` (X), X a number
      `section.key` = X / `section.key = X` (default) / `section.key = X`, the default
      `key` (default X) / `key` (X), X a number / `key` = X, in a part of a page that names the section
    X is a number (8,000), a list (5, 9, 17 or [1.0, 6.95] or {5, 9}), on/off/true/false or a word. Skipped as
    not a default, or ambiguous: a key-only form where no section named there has the key, or where the sections
    named disagree on its default; 'with `s.k` = X' (a setting); a list left open (0.05, 0.1, ..., 0.7); a
    description after 'default' ("default the map's file name"); `s.k = X` without 'default' after it."""
    out = []
    bl = blocks(text)
    for rx, has_section in DEFAULT_FORMS:
        for m in re.finditer(rx, text):
            if re.match(r"\s*,\s*\.\.\.", text[m.end():]) or m.group(m.lastindex) in NOT_VALUES:
                continue
            if "=" in m.group(0) and re.search(r"\b(?:with|if|when|where|set)\s*$", text[max(0, m.start() - 8):m.start()], re.I):
                continue
            if has_section:
                s, k, v = m.group(1), m.group(2), m.group(3)
                if s not in cfg or k not in cfg[s]:
                    continue
                candidates = [s]
            else:
                k, v = m.group(1), m.group(2)
                named = sections_named(block_at(bl, m.start()).scope(text), cfg)
                candidates = [s for s in named if k in cfg[s]]
                if not candidates or len({json.dumps(cfg[s][k]) for s in candidates}) > 1:
                    continue
            for s in candidates:
                out.append((m.start(), s, k, " ".join(m.group(0).split()), parse_value(v)))
    return out


def test_the_defaults_the_docs_quote_are_the_code_defaults():
    """Where README.md or docs/ say what an option's default is (the forms of quoted_defaults_in), it is the value
    configs/default.json holds, which is generated from the code's declarations."""
    cfg = config_sections()
    found, wrong = 0, []
    for page in doc_pages():
        text = read(page)
        for offset, s, k, quoted, value in quoted_defaults_in(text, cfg):
            found += 1
            if not agrees(value, cfg[s][k]):
                wrong.append(f"{where(page, text, offset)}: \"{quoted}\" says {value!r}, configs/default.json has "
                             f"{s}.{k} = {json.dumps(cfg[s][k])}")
    assert found > 40, f"the patterns found only {found} quoted defaults"
    assert not wrong, "defaults in the docs that are not the code's:\n" + "\n".join(wrong)


def test_the_default_patterns():
    """The forms on a made-up page, with the values they read, and the ones they must leave alone."""
    cfg = {"wks": {"k_values": [5, 9], "variance": 6.0, "normalisation": "none"}, "eval": {"num_samples": 1000},
           "fmap": {"pred_map": True, "seed": 1}, "refine": {"seed": 2}, "gtmatch": {"tolerance": 1e-10}}
    page = ("`wks.k_values`, default 5, 9. `wks.variance` (6) and `wks.normalisation = none` (the default).\n"
            "`fmap.pred_map` (default off). With `eval.num_samples` = 0 all. `eval.num_samples` = 1,000.\n\n"
            "## Game (section `gtmatch`)\n\n`tolerance` (1e-10), `seed` (7).\n\n"
            "## Maps (the `fmap` and `refine` sections)\n\n`seed` (1).\n")
    got = [(s, k, v) for _, s, k, _, v in quoted_defaults_in(page, cfg)]
    assert sorted(got, key=str) == sorted([("wks", "k_values", [5.0, 9.0]), ("wks", "variance", 6.0),
                                           ("wks", "normalisation", "none"), ("fmap", "pred_map", False),
                                           ("eval", "num_samples", 1000.0), ("gtmatch", "tolerance", 1e-10)], key=str)
    assert not agrees(False, True) and agrees(1000.0, 1000) and agrees([5.0, 9.0], [5, 9]) and not agrees(5.0, [5, 9])


# ----------------------------------------------------------------------------------------------------------
# 5. Tables of recorded results are the recorded results


def _results_table_module():
    import importlib.util
    spec = importlib.util.spec_from_file_location("results_table", ROOT / "scripts" / "results_table.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_docs_tables_of_recorded_results_are_those_results():
    """A page that links a recorded table (tests/e2e/golden/NAME.table.csv) shows, as the next table after the
    link, exactly what scripts/results_table.py prints from that file: a rerun that records new figures fails
    here until the page shows them."""
    render = _results_table_module().render
    link = re.compile(r"\]\(([^)]*tests/e2e/golden/[\w.-]+\.table\.csv)\)")
    problems, checked = [], 0
    for page in [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]:
        lines = page.read_text(encoding="utf-8").splitlines()
        for number, line in enumerate(lines):
            for target in link.findall(line):
                csv_path = (page.parent / target).resolve()
                if not csv_path.exists():
                    problems.append(f"{rel(page)}:{number + 1}: {target} does not exist")
                    continue
                start = next((k for k in range(number + 1, len(lines)) if lines[k].startswith("|")), None)
                if start is None or any(lines[k].startswith("#") for k in range(number + 1, start)):
                    problems.append(f"{rel(page)}:{number + 1}: no table follows the link to {target} in its section")
                    continue
                end = start
                while end < len(lines) and lines[end].startswith("|"):
                    end += 1
                expected = render(str(csv_path))
                if lines[start:end] != expected:
                    problems.append(f"{rel(page)}:{start + 1}: the table is not {target}'s; "
                                    f"scripts/results_table.py {rel(csv_path)} prints:\n" + "\n".join(expected))
                checked += 1
    assert not problems, "\n".join(problems)
    assert checked >= 2, "the demo's and tosca-quick's recorded tables are shown in docs/results.md"


def test_results_table_renders_each_method_plain_and_symmetric(tmp_path):
    """The renderer itself, on a table written here: the rows in the docs' order, plain before symmetric."""
    csv_file = tmp_path / "table.csv"
    csv_file.write_text("curve,errors,evaluations,vertices,mean,within_0.05,within_0.10,auc\n"
                        "zoomout,plain,1,100,0.0123,0.95,0.99,0.9\n"
                        "zoomout,symmetric,1,100,0.01,0.97,1,0.9\n"
                        "forest,plain,1,100,0.2,0.5,0.6,0.5\n")
    lines = _results_table_module().render(str(csv_file))
    assert lines[2] == "| forest (most likely labels) | 20.00 / 50.0% / 60.0% | - | 100 |"
    assert lines[3] == "| forest + regularisation + ZoomOut | 1.23 / 95.0% / 99.0% | 1.00 / 97.0% / 100.0% | 100 |"
    assert len(lines) == 4


# ----------------------------------------------------------------------------------------------------------
# 6. The README's headline figures and the library's layering


def test_the_readmes_headline_figures_are_those_of_docs_results():
    """Every figure in a row of the README's headline table (the final maps of the experiments) appears in the
    section of docs/results.md for that experiment: the README restates the measured tables, it does not keep
    figures of its own that could drift from them."""
    readme = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    results = (ROOT / "docs" / "results.md").read_text(encoding="utf-8")
    sections = {}
    for part in re.split(r"\n(?=### )", results):
        heading = part.splitlines()[0]
        name = re.match(r"### ([\w-]+)", heading)
        if name:
            sections.setdefault(name.group(1), part)
    start = next(i for i, line in enumerate(readme) if line.startswith("| experiment | what it measures | rfcorr |"))
    problems, rows = [], 0
    for number in range(start + 2, len(readme)):
        line = readme[number]
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        experiment = re.search(r"`([\w-]+)`", cells[0])
        assert experiment, f"README.md:{number + 1}: the row does not start with an experiment's name"
        section = sections.get(experiment.group(1))
        if section is None:
            problems.append(f"README.md:{number + 1}: docs/results.md has no section '### {experiment.group(1)}'")
            continue
        rows += 1
        for figure in re.findall(r"\d+\.\d+", cells[2]):
            if figure not in section:
                problems.append(f"README.md:{number + 1}: {figure} ({experiment.group(1)}) is not in docs/results.md's "
                                f"section of that experiment")
    assert not problems, "\n".join(problems)
    assert rows >= 3


def test_the_library_modules_include_each_other_without_a_cycle():
    """common/<module>/ files include other modules' headers in one direction only (docs/layout.md)."""
    deps = {}
    for path in (ROOT / "common").glob("*/*.[ch]pp"):
        module = path.parent.name
        for included in re.findall(r'#include "([a-z_]+)/', path.read_text(encoding="utf-8")):
            if included != module:
                deps.setdefault(module, set()).add(included)
    state = {}

    def visit(module, trail):
        if state.get(module) == "done":
            return
        assert state.get(module) != "open", "include cycle: " + " -> ".join(trail + [module])
        state[module] = "open"
        for d in sorted(deps.get(module, ())):
            visit(d, trail + [module])
        state[module] = "done"

    for module in sorted(deps):
        visit(module, [])
    assert len(deps) >= 10
