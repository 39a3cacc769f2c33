"""What a study run leaves in its output folder, and the text it prints.

Package map:

- ``csv_text``: CSV text of table columns (the bulk of a study's output).
- ``tables``: chunk files and their streaming merge into the result tables.
- ``chunk_summaries``: per variant, the numeric columns of its configurations, by chunk.
- ``manifest``: run.json: what ran, with which software, on what, and how long it took.
- ``output_folder``: whose results a folder holds, and the files a new run leaves stale.
- ``plot_plans``: the plain-data plans of a study's plots, for :mod:`isodesign.plots`.
- ``plausibility``: warnings about results no real arm would give.
- ``report``: report.md: what was run, the headline table, the plots and the verdicts.
"""
