<posture name="any-arm" chains="singlearm base"><joint name="x" position="1e400"/></posture>
