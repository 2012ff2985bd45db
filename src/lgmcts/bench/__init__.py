"""Benchmarks: versioned task suites, baselines, the evaluator and reports (paper V).

>>> from lgmcts.bench import get_suite
>>> get_suite("elgr-v1").size
1600
>>> get_suite("structformer-v1").family_of(9046)
'dinner'
"""

from lgmcts.bench.judge import goals_match
from lgmcts.bench.methods import RunConfig, evaluate, method_names, register_method
from lgmcts.bench.report import write_report
from lgmcts.bench.results import RECORD_FIELDS
from lgmcts.bench.runner import RunSummary, run_suite
from lgmcts.bench.registry import get_suite, register_suite, suite_ids
from lgmcts.bench.suite import SuiteSpec, Task, read_task, task_id, write_task

__all__ = ["RECORD_FIELDS", "RunConfig", "RunSummary", "SuiteSpec", "Task", "evaluate", "get_suite", "goals_match",
           "method_names", "read_task", "register_method", "register_suite", "run_suite", "suite_ids", "task_id",
           "write_task", "write_report"]
