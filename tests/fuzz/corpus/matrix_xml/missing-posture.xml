<conditions><postural name="p" posture="no-such-posture.xml"/></conditions>
