# (filled by later steps)
