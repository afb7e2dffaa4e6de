#!/usr/bin/env python3
"""Write the seed corpus of the fuzz targets to fuzz/seeds/ (git-ignored; the minimised corpus
under fuzz/corpus/ is what is kept): every .smc file, the body of every `controller! { … }` in the
repository's Rust files, every Rust string literal that reads like a description (has `sample_time`
and `scheme`; `{{`/`}}` of format strings undoubled), and the code blocks of GRAMMAR.md."""
import hashlib, pathlib, re

root = pathlib.Path(__file__).resolve().parent.parent
out = root / "fuzz" / "seeds"
out.mkdir(exist_ok=True)
skip = ("target", "fuzz", ".git")
files = [p for p in root.rglob("*") if p.is_file() and not any(s in p.relative_to(root).parts for s in skip)]
seeds = []

def body_after(text, i):
    """The text between the brace at or after i and its matching close brace."""
    i = text.find("{", i)
    depth, j = 0, i
    while j < len(text):
        depth += {"{": 1, "}": -1}.get(text[j], 0)
        if depth == 0:
            return text[i + 1:j]
        j += 1
    return None

for p in files:
    if p.suffix == ".smc":
        seeds.append(p.read_text())
    elif p.suffix == ".rs":
        t = p.read_text(errors="replace")
        for m in re.finditer(r"controller!\s*\{", t):
            b = body_after(t, m.end() - 1)
            if b:
                seeds.append(b)
        for m in re.finditer(r'r(#*)"(.*?)"\1|"((?:[^"\\]|\\.)*)"', t, re.S):
            s = m.group(2) if m.group(2) is not None else m.group(3).replace('\\"', '"').replace("\\n", "\n")
            if "sample_time" in s and "scheme" in s:
                seeds.append(s.replace("{{", "{").replace("}}", "}"))
    elif p.name == "GRAMMAR.md":
        seeds += re.findall(r"```text\n(.*?)```", p.read_text(), re.S)

n = 0
for s in seeds:
    h = hashlib.sha1(s.encode()).hexdigest()
    f = out / h
    if not f.exists():
        f.write_text(s)
        n += 1
print(f"{n} seeds in {out}")
