"""The league's simulator protocol (FIRASim): messages, frames, a client, a fake."""
