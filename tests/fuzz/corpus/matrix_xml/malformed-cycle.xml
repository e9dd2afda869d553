<conditions><all name="a" of="b"/><all name="b" of="a"/></conditions>
