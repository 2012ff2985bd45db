"""Benchmarks: versioned task suites, baselines, the evaluator and reports (paper V).

>>> from lgmcts.bench import get_suite
>>> get_suite("elgr-v1").size
1600
"""

from lgmcts.bench.suite import SuiteSpec, Task, get_suite, read_task, register_suite, suite_ids, task_id, write_task

__all__ = ["SuiteSpec", "Task", "get_suite", "read_task", "register_suite", "suite_ids", "task_id", "write_task"]
