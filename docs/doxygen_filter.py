#!/usr/bin/env python3
"""Doxygen INPUT_FILTER for coscad's headers (docs/Doxyfile.in).

The headers are documented in plain `//` comments, written to be read in
the code (the equation, its thesis number, why), which Doxygen ignores.
Rather than rewrite them as `///`, this filter hands Doxygen the same text
marked as documentation, leaving every line where it was (line numbers in
the reference stay the source's):

- the comment block at the top of a header is the file's description
  (`///`, ending in `@file`);
- a comment block directly above a declaration documents it (`///`);
- a comment after a member or enumerator on its line (`int x;  // text`),
  and the comment lines aligned under it, document that member (`///<`);
- text such as `<source>` or `<key>` in a comment is shown as written,
  not read as an HTML tag; a backslash or an at sign is shown as written,
  not read as a Doxygen command.

Comments inside function bodies, and blocks followed by a blank line, an
#include or a closing brace, stay plain comments. Usage (Doxygen runs it):
    doxygen_filter.py FILE      prints the filtered FILE on standard output
"""
import re
import sys

COMMENT = re.compile(r"^(\s*)//(?!/)(.*)$")
TRAILING = re.compile(r"^(.*?[;,])(\s*)//(?!/)(.*)$")
NOT_A_DECLARATION = re.compile(r"^\s*($|#|}|namespace\b|public:|private:|protected:|//)")


def escape(text):
    """Comment text as Doxygen shows it literally. `Code spans` and "quoted
    text" are left alone: Doxygen shows them as written already (and would
    show an escape in them as a backslash)."""
    out = []
    for i, part in enumerate(re.split(r"(`[^`]*`|\"[^\"]*\")", text)):
        if i % 2 == 0:
            part = part.replace("\\", "\\\\").replace("@", "\\@")
            part = part.replace("<", "\\<").replace(">", "\\>")
            part = part.replace("#", "\\#").replace("%", "\\%")
            # Dots after a space at the end of a line would end a list (only
            # there: an escaped dot would end a brief description).
            part = re.sub(r"(?<=\s)\.+\s*$", lambda m: "\\." * len(m.group().strip()), part)
            # "--" and "---" as written, not dashes
            part = re.sub(r"(?<!-)-{2,3}(?!-)", lambda m: "\\" + m.group(), part)
        out.append(part)
    return "".join(out)


def filter_header(lines):
    out = list(lines)
    n = len(lines)
    depth = 0        # braces open in function bodies (0: at namespace/class level)
    scopes = []      # for each open brace: True when it opens a body
    i = 0
    top = True       # still in the file's leading comment block
    trailing_col = None
    while i < n:
        line = lines[i]
        m = COMMENT.match(line)
        if m and depth == 0:
            # A block of comment-only lines.
            j = i
            while j < n and COMMENT.match(lines[j]):
                j += 1
            col = len(m.group(1))
            if top:
                # @file last on the block's last line: no name after it
                # (the name would be the rest of its line), this file.
                for k in range(i, j):
                    mk = COMMENT.match(lines[k])
                    out[k] = mk.group(1) + "///" + escape(mk.group(2)) + (" @file" if k == j - 1 else "")
            elif trailing_col is not None and col == trailing_col:
                # Aligned under a trailing comment: its continuation.
                for k in range(i, j):
                    mk = COMMENT.match(lines[k])
                    if len(mk.group(1)) != trailing_col:
                        break
                    out[k] = mk.group(1) + "///<" + escape(mk.group(2))
            elif j < n and not NOT_A_DECLARATION.match(lines[j]):
                for k in range(i, j):
                    mk = COMMENT.match(lines[k])
                    out[k] = mk.group(1) + "///" + escape(mk.group(2))
            top = False
            trailing_col = None
            i = j
            continue
        if line.strip():
            top = False
        trailing_col = None
        code = line.split("//", 1)[0]
        t = TRAILING.match(line)
        if t and depth == 0 and '"' not in t.group(1):
            out[i] = t.group(1) + t.group(2) + "///<" + escape(t.group(3))
            trailing_col = len(t.group(1)) + len(t.group(2))
        # Brace depth of function bodies: a brace opened on a line that has
        # a closing parenthesis (a function's head) or after `= ` is a body;
        # namespaces, classes and enums are not.
        for ch in code:
            if ch == "{":
                body = depth > 0 or bool(re.search(r"\)\s*(const\s*)?(noexcept\s*)?(override\s*)?(->[^{]*)?\{", code)) \
                    or bool(re.search(r"=\s*\{", code)) or bool(re.search(r"\[.*\]\s*(\(.*\))?\s*\{", code))
                scopes.append(body)
                if body:
                    depth += 1
            elif ch == "}":
                if scopes and scopes.pop():
                    depth -= 1
        i += 1
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: doxygen_filter.py FILE")
    with open(sys.argv[1], encoding="utf-8") as f:
        lines = f.read().split("\n")
    sys.stdout.write("\n".join(filter_header(lines)))


if __name__ == "__main__":
    main()
