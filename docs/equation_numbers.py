#!/usr/bin/env python3
"""Equation numbers of the compiled paper for the equation labels of its LaTeX source.

    python3 docs/equation_numbers.py PAPER.tex            # a Markdown table (README.md)
    python3 docs/equation_numbers.py PAPER.tex --csv      # label,number (docs/equation-numbers.csv)

The labels, such as (fbtop), are how this project names equations everywhere; a reader of
the PDF needs the numbers. The script numbers the displayed equations as LaTeX (amsart, one
counter for the whole paper, no \\numberwithin) does: every `equation`, `multline` and
`eqnarray`/`align`/`gather`/`flalign` line gets the next number unless the environment is
starred or the line has \\nonumber or \\notag; \\[ \\], $$ $$ and the starred forms get none;
a \\tag{...} replaces the number of its line. Lines are split at the `\\\\` of the outer
environment only (not inside an inner matrix, `gathered` or `cases`, nor inside braces).
"""

import re
import sys

NUMBERED_ONE = {"equation", "multline"}
NUMBERED_LINES = {"align", "gather", "eqnarray", "flalign", "alignat"}


def strip_comments(text):
    return re.sub(r"(?<!\\)%.*", "", text)


def split_lines(body):
    """The lines of an environment body, split at top-level `\\\\`."""
    lines, cur, depth, i = [], [], 0, 0
    while i < len(body):
        if body.startswith("\\begin{", i) or body.startswith("\\left", i):
            depth += 1
        elif body.startswith("\\end{", i) or body.startswith("\\right", i):
            depth -= 1
        c = body[i]
        if c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
        if body.startswith("\\\\", i) and depth == 0:
            lines.append("".join(cur))
            cur = []
            i += 2
            continue
        cur.append(c)
        i += 1
    lines.append("".join(cur))
    # a trailing \\ leaves an empty line that gets no number
    if len(lines) > 1 and not lines[-1].strip():
        lines.pop()
    return lines


def labels_of(text):
    return re.findall(r"\\label\{([^}]*)\}", text)


def number(tex):
    """[(label, number)] in the order of the paper; the number is a string."""
    body = strip_comments(tex)
    start = body.find("\\begin{document}")
    body = body[start:] if start >= 0 else body
    env = re.compile(r"\\begin\{(" + "|".join(sorted(NUMBERED_ONE | NUMBERED_LINES)) + r")(\*?)\}")
    out, counter, pos = [], 0, 0
    while True:
        m = env.search(body, pos)
        if not m:
            break
        name, star = m.group(1), m.group(2)
        end_tag = "\\end{" + name + star + "}"
        end = body.find(end_tag, m.end())
        if end < 0:
            raise SystemExit(f"unclosed {name}{star} at offset {m.start()}")
        inner = body[m.end():end]
        pos = end + len(end_tag)
        parts = [inner] if name in NUMBERED_ONE else split_lines(inner)
        for part in parts:
            tag = re.search(r"\\tag\*?\{([^}]*)\}", part)
            numbered = not star and not re.search(r"\\(nonumber|notag)\b", part)
            if tag:
                num = tag.group(1)
            elif numbered:
                counter += 1
                num = str(counter)
            else:
                num = None
            for lab in labels_of(part):
                if num is None:
                    raise SystemExit(f"label {lab} on an unnumbered line")
                out.append((lab, num))
    return out


def markdown(pairs, columns=4):
    head = "| " + " | ".join(["label", "eq."] * columns) + " |"
    rule = "|" + "---|" * (2 * columns)
    rows = []
    per = -(-len(pairs) // columns)
    for r in range(per):
        cells = []
        for c in range(columns):
            k = c * per + r
            if k < len(pairs):
                lab, num = pairs[k]
                cells += [f"({lab})", f"({num})"]
            else:
                cells += ["", ""]
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join([head, rule] + rows)


def main():
    args = sys.argv[1:]
    if not args or args[0].startswith("-"):
        raise SystemExit(__doc__)
    with open(args[0], encoding="utf-8") as f:
        pairs = number(f.read())
    if "--csv" in args[1:]:
        print("label,number")
        for lab, num in pairs:
            print(f"{lab},{num}")
    else:
        print(markdown(pairs))


if __name__ == "__main__":
    main()
