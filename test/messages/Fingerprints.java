// Prints "type fingerprint" for each spl type named on the command line, read
// from the generated Java classes (the jar lcm-spy uses).
public class Fingerprints {
    public static void main(String[] args) throws Exception {
        for (String name : args) {
            Class<?> c = Class.forName("spl." + name);
            long fp = c.getField("LCM_FINGERPRINT").getLong(null);
            System.out.println(name + " " + fp);
        }
    }
}
