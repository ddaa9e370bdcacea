"""The notebooks' helpers (not library code): publishing figures and animations, writing
a chapter's numbers, the tables and the "Run it yourself" sections (:mod:`.tools`)."""
