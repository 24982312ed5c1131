"""The identity suite: inputs that are already clean curve networks, which should come back as themselves."""
