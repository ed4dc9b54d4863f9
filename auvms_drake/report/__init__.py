"""What a run writes and shows: output folders, figures, recordings, diagram graphs, progress."""
