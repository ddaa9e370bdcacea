"""The notebooks' helpers (not library code): a chapter's publisher and number recorder
(:mod:`.chapter`) and the reproduction audit's tables (:mod:`.audit_tables`)."""

from geogait.book.chapter import Chapter, fmt_radius, fmt_zero, markdown_table, run_it_yourself

__all__ = ["Chapter", "markdown_table", "run_it_yourself", "fmt_zero", "fmt_radius"]
