"""The league's simulator protocol (FIRASim) and referee protocol (VSSRef): messages,
frames, a client, a fake, the referee's commands and placements."""
