"""SPH wave generation (SPEC section 8): piston theory and wave analysis (`theory`), the 2D
flume (`tank`), its run and analysis (`flume`), and `wecpipe waves` (`command`)."""
