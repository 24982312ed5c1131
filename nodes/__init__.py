"""Pure stage functions, one public function per module, grouped by pipeline stage."""
