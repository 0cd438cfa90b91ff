"""Stage 11: the headline numbers (``summary.json``), the paper comparison and the shared
figure style."""
