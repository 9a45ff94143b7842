"""The README's embedding example is samples/embedding/minimal.cpp, line for line (after the
file's @brief line), so the code a reader copies is the code the build compiles and the tests
run. Usage: check_readme_example.py README.md minimal.cpp"""
import sys

readme, sample = sys.argv[1], sys.argv[2]
text = open(readme, encoding="utf-8").read()
section = text.index("## Embedding")
start = text.index("```cpp\n", section) + len("```cpp\n")
block = text[start:text.index("```", start)].splitlines()
source = open(sample, encoding="utf-8").read().splitlines()[1:]
if block != source:
    for number, (a, b) in enumerate(zip(block, source), start=1):
        if a != b:
            print(f"line {number} differs:\n  README: {a}\n  sample: {b}")
            break
    else:
        print(f"lengths differ: README {len(block)} lines, sample {len(source)}")
    sys.exit(1)
print(f"README example = {sample} ({len(block)} lines)")
