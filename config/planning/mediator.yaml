# mediator node parameters (private, ~name).
service_timeout:   300.0   # [s] per call to a team's query_batch / assign; default 300.0
retries:           1       # extra attempts after a failed or timed-out call; default 1
