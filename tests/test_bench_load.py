"""The load generator's report, read as the bench reads it (wrk's own output format)."""

from __future__ import annotations

import pytest

from service.bench.load import parse

REPORT = """Running 10s test @ http://127.0.0.1:8000/recognize
  2 threads and 16 connections
  Thread Stats   Avg      Stdev     Max   +/- Stdev
    Latency     4.95ms    2.10ms  41.32ms   80.12%
    Req/Sec     1.62k   140.12     1.91k    71.00%
  Latency Distribution
     50%    4.52ms
     75%    5.80ms
     90%    7.30ms
     99%   12.91ms
  32310 requests in 10.01s, 120.33MB read
  Socket errors: connect 0, read 2, write 0, timeout 1
  Non-2xx or 3xx responses: 4
Requests/sec:   3227.80
Transfer/sec:     12.02MB
"""


def test_a_report_gives_throughput_percentiles_and_every_error() -> None:
    load = parse("POST /recognize symbolic", 16, REPORT)
    assert load.requests == 32310 and load.seconds == pytest.approx(10.01)
    assert load.requests_per_s == pytest.approx(3227.80)
    assert load.p50_s == pytest.approx(4.52e-3) and load.p99_s == pytest.approx(12.91e-3)
    assert load.errors == 2 + 1 + 4  # socket errors and answers that were not 2xx


def test_a_report_without_errors_and_in_microseconds() -> None:
    clean = REPORT.replace("  Socket errors: connect 0, read 2, write 0, timeout 1\n", "")
    clean = clean.replace("  Non-2xx or 3xx responses: 4\n", "").replace("4.52ms", "812.00us")
    load = parse("GET /health", 1, clean)
    assert load.errors == 0 and load.p50_s == pytest.approx(812e-6)


def test_a_report_that_is_not_wrk_s_is_refused() -> None:
    with pytest.raises(ValueError, match="wrk's report has no"):
        parse("x", 1, "connection refused\n")
