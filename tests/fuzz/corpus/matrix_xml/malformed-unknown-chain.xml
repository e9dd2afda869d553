<tasks><pcanned name="w" kinematic-chain="tail" trajectory-set="wave.xml" parameters="duration=float period=float"/></tasks>
