# rope::render: OSMesa off-screen renders written as PNG, and the report figures.
# Draws plain geometry handed to it; depends on no other rope module.
