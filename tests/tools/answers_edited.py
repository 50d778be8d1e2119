"""answers_edited.py ANSWERS_PY BUILD_DIR WORK_FILE: the answers document's check passes on a
copy of docs/answers.md and fails once a number of it is edited (exercise 1's row: its command
takes a second). Exits 1 when either does not hold."""
import re
import shutil
import subprocess
import sys

answers_py, build, work = sys.argv[1:4]
source = __file__.rsplit("/tests/", 1)[0] + "/docs/answers.md"


def check(path):
    return subprocess.run([sys.executable, answers_py, build, "--check", "--only", "ex1", "--docs", path],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


shutil.copyfile(source, work)
intact = check(work)
with open(work) as f:
    text = f.read()
row = next(line for line in text.splitlines() if line.startswith("| velocity variance"))
value = row.split(" | ")[1]
edited_value = re.sub(r"\d(?=\D*$)", lambda m: str((int(m.group()) + 1) % 10), value)  # the last digit, +1
with open(work, "w") as f:
    f.write(text.replace(row, row.replace(" | " + value + " | ", " | " + edited_value + " | ", 1)))
edited = check(work)
print("intact copy: exit %d; with %s edited to %s: exit %d" % (intact.returncode, value, edited_value, edited.returncode))
print(edited.stdout)
sys.exit(0 if intact.returncode == 0 and edited.returncode == 1 and edited_value in edited.stdout else 1)
