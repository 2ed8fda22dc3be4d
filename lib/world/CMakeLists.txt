# world: see lib/world
