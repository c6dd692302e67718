// puppetry-bench — placeholder until its component lands.
