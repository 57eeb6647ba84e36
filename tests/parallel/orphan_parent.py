"""A parent that starts two workers on endless tasks and waits: the test kill -9s it.

Usage: python orphan_parent.py FOLDER (each task marks its start there).
"""

import sys

import parallel_tasks

from gielis.parallel import ProcessExecutor

if __name__ == "__main__":
    with ProcessExecutor(2) as ex:
        for _ in ex.map(parallel_tasks.sleep_forever, range(4), context=sys.argv[1]):
            sys.exit("a task that sleeps for ten minutes returned")
