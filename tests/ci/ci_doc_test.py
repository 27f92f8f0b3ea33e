#!/usr/bin/env python3
"""docs/ci.md's simulated pipeline, run as written.

Reads the GitLab job and the Jenkinsfile of the simulated pipeline from the page, checks that the
Jenkinsfile's sh steps are the GitLab job's script lines and that both keep the same artifacts, runs
the lines in a fresh folder as a runner would (ldvrig on the PATH, FAT_ARGS naming the quick plan),
and checks what they leave: every command exited 0, each JUnit file the reports name exists and
validates against both schemas, every artifact path exists, and each attachment line of a JUnit
file names a file that is there.

usage: ci_doc_test.py LDVRIG DOCS_CI_MD QUICK_PLAN SCHEMAS_DIR SCRATCH
"""
import glob
import os
import re
import shutil
import subprocess
import sys

import yaml


def fenced_block(text, heading, language):
    """The first ```language block after the heading."""
    at = text.index("\n## " + heading + "\n")
    start = text.index("```" + language + "\n", at) + len(language) + 4
    return text[start:text.index("```", start)]


def main():
    ldvrig, doc, quick_plan, schemas, scratch = sys.argv[1:6]
    text = open(doc, encoding="utf-8").read()
    gitlab = yaml.safe_load(fenced_block(text, "GitLab CI, simulated hardware", "yaml"))
    jenkins = fenced_block(text, "Jenkins, simulated hardware", "groovy")
    job = gitlab["ldv-simulated"]
    script = job["script"]
    steps = re.findall(r"^\s*sh '(.*)'$", jenkins, re.MULTILINE)
    problems = []
    if steps != script:
        problems.append("the Jenkinsfile's sh steps are not the GitLab job's script:\n  %s\n  %s" % (steps, script))
    gitlab_paths = sorted(p.rstrip("/") for p in job["artifacts"]["paths"])
    archived = re.search(r"archiveArtifacts artifacts: '([^']*)'", jenkins).group(1)
    jenkins_paths = sorted(p.strip().rstrip("/") for p in archived.split(","))
    if gitlab_paths != jenkins_paths:
        problems.append("the pipelines keep other artifacts: %s against %s" % (jenkins_paths, gitlab_paths))
    junit_glob = job["artifacts"]["reports"]["junit"]
    if re.search(r"junit testResults: '([^']*)'", jenkins).group(1) != junit_glob:
        problems.append("the pipelines publish other JUnit files")

    # A fresh job folder, ldvrig on the PATH, the pipeline's variables as GitLab sets them.
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    env = dict(os.environ)
    env["PATH"] = os.path.dirname(os.path.abspath(ldvrig)) + os.pathsep + env["PATH"]
    env.update({k: str(v) for k, v in gitlab.get("variables", {}).items()})
    env["FAT_ARGS"] = "--plan " + quick_plan
    env["XDG_DATA_HOME"] = os.path.join(scratch, ".data")  # no results database of the user's
    for line in script:
        done = subprocess.run(["bash", "-e", "-c", line], cwd=scratch, env=env, capture_output=True, text=True)
        print("$ %s\n%s%s(exit %d)" % (line, done.stdout[-2000:], done.stderr[-2000:], done.returncode))
        if done.returncode != 0:
            problems.append("exit %d: %s" % (done.returncode, line))
            break

    reports = sorted(glob.glob(os.path.join(scratch, junit_glob)))
    if len(reports) != 2:
        problems.append("the JUnit files are %s, not the conformance suite's and the FAT's" % reports)
    for report in reports:
        for schema in ("windyroad-JUnit.xsd", "jenkins-xunit-junit-10.xsd"):
            check = subprocess.run(["xmllint", "--noout", "--schema", os.path.join(schemas, schema), report], capture_output=True, text=True)
            if check.returncode != 0:
                problems.append("%s does not validate against %s: %s" % (report, schema, check.stderr))
        for attached in re.findall(r"\[\[ATTACHMENT\|([^\]]*)\]\]", open(report, encoding="utf-8").read()):
            if not os.path.isfile(os.path.join(scratch, attached)):
                problems.append("%s attaches %s, which the job did not leave" % (report, attached))
    fat = os.path.join(scratch, "reports", "fat.xml")
    if os.path.exists(fat) and "[[ATTACHMENT|out/fat/record.json]]" not in open(fat, encoding="utf-8").read():
        problems.append("the FAT's JUnit file does not attach its record by the job's relative path")
    for path in gitlab_paths:
        if not os.path.exists(os.path.join(scratch, path)):
            problems.append("the artifact %s is not there" % path)

    for p in problems:
        print("PROBLEM: " + p)
    if problems:
        return 1
    print("the simulated pipeline ran as written: %d commands, %d JUnit files, %d artifacts" % (len(script), len(reports), len(gitlab_paths)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
